# Realism feature 1: a physical ball and robots that play. The ball rolls freely, slowed by
# rolling resistance (0.5 m/s^2, see ball.rolling_deceleration in thesis.yaml), bounces off walls
# and robots, and is kicked at 2 to 6 m/s by robots that chase it, line up behind it and kick it
# towards a random point; the thesis's random walk and its 2 m/s cap are gone. Everything else is
# the thesis world.
ball:
  model: physical
robots:
  behaviour: play
