# expect: opponent_named_like_robot.yaml:4:8: opponents.team[0].name: 'beta' is the name of robots.team[1] too
opponents:
  team:
    - {name: beta, start: [3, 0, 0]}
