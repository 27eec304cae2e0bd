# expect: network.good.latency_sd: -0.01 is out of range
network:
  good:
    latency_sd: -0.01
