# expect: ball.start: overlaps robots.team[0]
ball:
  start: [-2.1, 0]
