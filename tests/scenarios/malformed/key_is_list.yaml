# expect: keys must be plain words
[a, b]: 1
