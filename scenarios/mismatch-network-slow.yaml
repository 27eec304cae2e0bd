# Mismatch: a network slower than the estimators were sized for. Both states take three times the
# thesis's latency (good: 60-105 ms, mean 105 ms; bad: 0.45-0.9 s, mean 0.9 s), beyond the
# out-of-sequence history the estimators keep (estimators.history: 16 frames, 0.48 s at 30 ms):
# much late data now arrives too late to be replayed. Loss, dwell and the condition are the
# thesis's.
network:
  good:
    latency_min: 0.06
    latency_mean: 0.105
    latency_sd: 0.03
  bad:
    latency_min: 0.45
    latency_mean: 0.9
    latency_sd: 0.3
