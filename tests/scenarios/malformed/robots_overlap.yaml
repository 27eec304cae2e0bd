# expect: robots.team[1].start: overlaps robots.team[0]
robots:
  team:
    - {name: a, start: [0, 1, 0]}
    - {name: b, start: [0.3, 1, 0]}
