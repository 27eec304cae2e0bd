# Mismatch: vision half as noisy as the estimators assume: the world's vision noise has half the
# standard deviation (a quarter of the variance) of what every estimator is told. Everything else
# is the thesis world.
sensors:
  vision:
    variance_along: 0.0009
    variance_across: 0.000225
