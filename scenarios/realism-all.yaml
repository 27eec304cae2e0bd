# Every realism feature at once: a physical ball kicked by robots that play, wheel odometry, and
# dynamic robots that push each other.
ball:
  model: physical
robots:
  behaviour: play
  dynamics: dynamic
sensors:
  odometry:
    source: wheels
