# expect: network.mean_bad_dwell: 0 is out of range
network:
  mean_bad_dwell: 0
