# expect: 'ball' is not allowed
robots:
  team:
    - {name: ball, start: [-2, 0, 0]}
