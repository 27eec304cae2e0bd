# expect: sensors.vision.occlusion: expected true or false
sensors:
  vision:
    occlusion: 3
