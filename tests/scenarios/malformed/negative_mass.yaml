# expect: robots.mass: -20 is out of range
robots:
  mass: -20
