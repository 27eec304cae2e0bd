# expect: unknown_top_key.yaml:2:1: durration: unknown key
durration: 30
