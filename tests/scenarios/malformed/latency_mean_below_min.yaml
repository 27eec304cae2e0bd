# expect: network.bad.latency_mean: 0.1 must exceed latency_min 0.15
network:
  bad:
    latency_mean: 0.1
