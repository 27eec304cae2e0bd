# expect: ball.start: [-2.1, 0] overlaps robots.team[0] (its start [-2, 0]; centres 0.1 m apart
ball:
  start: [-2.1, 0]
