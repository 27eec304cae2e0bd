# Mismatch: odometry that reads every distance 3 % too long (a wheel radius off by 3 %); the
# estimators assume unbiased odometry. Everything else is the thesis world.
sensors:
  odometry:
    scale: 1.03
