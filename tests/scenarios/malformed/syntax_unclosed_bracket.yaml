# expect: YAML syntax error
duration: [1, 2
