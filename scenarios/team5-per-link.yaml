# Five robots on a larger field (12 x 8 m), each ordered pair of robots with its own hidden network
# state instead of one shared by all links: the thesis world grown to a five-robot team, where a
# world model sees fewer landmarks at once (the vision range stays 4 m) and each teammate's
# messages are late or lost on their own schedule. Everything not listed is the thesis world.
field:
  length: 12
  width: 8
robots:
  team:
    - {name: alpha, start: [-3, 0, 0]}
    - {name: beta, start: [-1, 2, -1.5707963267948966]}
    - {name: gamma, start: [-1, -2, 1.5707963267948966]}
    - {name: delta, start: [2, 1, 3.141592653589793]}
    - {name: epsilon, start: [2, -1, 3.141592653589793]}
sensors:
  vision:
    landmarks:
      - [-6, -4]
      - [-6, 4]
      - [6, -4]
      - [6, 4]
      - [0, -4]
      - [0, 4]
      - [0, -1]
      - [0, 1]
      - [-6, -2]
      - [-6, 2]
      - [-4.5, -2]
      - [-4.5, 2]
      - [6, -2]
      - [6, 2]
      - [4.5, -2]
      - [4.5, 2]
      - [-3, -4]
      - [-3, 4]
      - [3, -4]
      - [3, 4]
network:
  links: per_link
