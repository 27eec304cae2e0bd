# Realism feature 3: robots as dynamic Box2D bodies with mass (20 kg), driven by impulses within
# their acceleration limits, so they push each other and the ball physically instead of stopping
# dead before a collision.
robots:
  dynamics: dynamic
