# expect: duration: 1e300 is out of range
duration: 1e300
