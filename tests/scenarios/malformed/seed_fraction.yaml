# expect: seed: '1.5' is not allowed; allowed: a whole number
seed: 1.5
