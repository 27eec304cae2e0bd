# expect: expected a mapping of keys, got a list
- duration: 3
