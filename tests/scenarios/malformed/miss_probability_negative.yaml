# expect: sensors.vision.miss_probability: -0.1 is out of range
sensors:
  vision:
    miss_probability: -0.1
