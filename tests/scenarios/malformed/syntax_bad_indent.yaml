# expect: YAML syntax error
robots:
  radius: 0.3
 max_speed: 2
