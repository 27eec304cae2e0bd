# expect: robots.team[0].start: expected [x, y, theta], got a list of 2
robots:
  team:
    - {name: a, start: [0, 0]}
