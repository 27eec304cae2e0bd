# expect: duration: .nan is not allowed: the value must be a finite number
duration: .nan
