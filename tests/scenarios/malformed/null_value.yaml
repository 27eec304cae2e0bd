# expect: duration: expected a number, got nothing
duration:
