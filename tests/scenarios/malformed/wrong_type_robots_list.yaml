# expect: robots: expected a mapping of keys, got a list
robots: [1, 2]
