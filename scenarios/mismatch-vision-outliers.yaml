# Mismatch: heavy-tailed vision. 3 % of detections are outliers whose noise is ten times wider (a
# contaminated Gaussian: glare, a wrong blob); the estimators assume the thesis's Gaussian noise.
# Everything else is the thesis world.
sensors:
  vision:
    outlier_probability: 0.03
    outlier_scale: 10
