# expect: seed: duplicated key (first given on line 2)
seed: 1
seed: 2
