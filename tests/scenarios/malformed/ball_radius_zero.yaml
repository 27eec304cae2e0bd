# expect: ball.radius: 0 is out of range
ball:
  radius: 0
