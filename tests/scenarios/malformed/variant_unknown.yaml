# expect: estimators.variant: 'U' is not allowed; allowed: one of O, P
estimators:
  variant: U
