# Mismatch: a compass that reads 0.05 rad (2.9 degrees, one noise sigma) too far counter-clockwise,
# every reading; the estimators assume an unbiased compass. Everything else is the thesis world.
sensors:
  compass:
    bias: 0.05
