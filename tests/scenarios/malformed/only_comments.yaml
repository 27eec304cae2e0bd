# expect: empty scenario
# nothing here
