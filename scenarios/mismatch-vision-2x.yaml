# Mismatch: vision twice as noisy as the estimators assume. The world's vision noise has twice the
# standard deviation (four times the variance, along and across the line of sight) of what every
# estimator is told (estimators.sensor_model keeps the thesis's values). Everything else is the
# thesis world.
sensors:
  vision:
    variance_along: 0.0144
    variance_across: 0.0036
