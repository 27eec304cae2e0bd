# expect: period: -0.03 is out of range
period: -0.03
