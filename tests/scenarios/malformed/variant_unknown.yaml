# expect: estimators.variant: 'Z9' is not allowed; allowed: one of O, P
estimators:
  variant: Z9
