# expect: sensors.vision.landmarks[2]: [9, 0] is outside the walls
sensors:
  vision:
    landmarks: [[0, 0], [1, 1], [9, 0]]
