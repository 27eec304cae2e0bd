# expect: network.bad.loss: 1.5 is out of range; allowed: [0, 1]
network:
  bad:
    loss: 1.5
