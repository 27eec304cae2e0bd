# expect: robots.team[0].name: 'al pha' is not allowed
robots:
  team:
    - {name: al pha, start: [-2, 0, 0]}
