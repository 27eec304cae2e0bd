# expect: expected a mapping of keys, got 'hello'
hello
