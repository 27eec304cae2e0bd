# expect: duration: .inf is not allowed
duration: .inf
