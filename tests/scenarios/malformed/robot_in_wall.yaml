# expect: robots.team[0].start: [5.4, 0] puts the robot (radius 0.25) through the walls
robots:
  team:
    - {name: a, start: [5.4, 0, 0]}
