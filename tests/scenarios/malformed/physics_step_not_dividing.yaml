# expect: physics_step: 0.007 does not divide the period 0.03 s
physics_step: 0.007
