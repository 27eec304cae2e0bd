# expect: duration: expected a number, got 'three'
duration: three
