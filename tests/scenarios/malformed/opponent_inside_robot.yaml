# expect: opponents.team[0].start: overlaps robots.team[0] (centres 0.3 m apart, less than two radii 0.5 m)
opponents:
  team:
    - {name: opp1, start: [-2, 0.3, 0]}
