# expect: ball.radius: duplicated key
ball:
  radius: 0.1
  radius: 0.2
