# expect: network.good.latency: unknown key; allowed here: latency_min
network:
  good:
    latency: 0.03
