# The suite `wmsim benchmark` runs (docs/benchmark.md). It is data: change anything in it and its
# version goes up, because a scorecard names the version it was made with and two scorecards of
# one version are comparable cell by cell. Worlds are shipped scenario files (scenarios/NAME.yaml),
# built into the program with it.
name: wmsim-bench
version: 1
worlds:
  - name: thesis
    why: the study the project reproduces; every built-in was tuned near it (on other seeds)
  - name: realism-all
    why: a physical ball kicked by robots that play, wheel odometry that slips, robots that push
  - name: team5-per-link
    why: five robots on a 12 x 8 m field, each link with its own network state
  - name: match
    why: three against three, opponents tracked and scored by GOSPA, a slower network
  - name: mismatch-vision-outliers
    why: vision with outliers the estimators do not assume
  - name: mismatch-network-slow
    why: a network slower than the latency the estimators assume
networks: [good, medium, bad]
# Evaluation seeds; disjoint from the tuning split 1001-1100 (docs/tuning.md).
seeds: [1, 20]
duration: 120      # simulated seconds per run
margin: 0.02       # practical margin of a verdict, a share of the reference's median
alpha: 0.05        # family-wise error rate of an entry's verdicts (Holm)
min_coverage: 0.9  # an entry scored at fewer of a cell's report times than this is marked
max_cpu_s: 60      # CPU seconds one run may take; past it the run is stopped and the entry marked
