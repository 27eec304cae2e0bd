# expect: period: 0 is out of range
period: 0
