# expect: robots.team[2].name: 'beta' is the name of robots.team[1] too
robots:
  team:
    - {name: alpha, start: [-2, 0, 0]}
    - {name: beta, start: [1, 1.5, 0]}
    - {name: beta, start: [1, -1.5, 0]}
