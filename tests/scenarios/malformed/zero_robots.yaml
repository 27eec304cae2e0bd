# expect: robots.team: 0 robots; allowed: 1 to 64
robots:
  team: []
