# expect: a second YAML document
[ab:] , 0
