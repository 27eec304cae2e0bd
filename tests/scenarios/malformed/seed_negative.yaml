# expect: seed: '-1' is not allowed; allowed: a whole number
seed: -1
