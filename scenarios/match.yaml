# Three against three: the thesis world with an opposing team on the field. The thesis's robots
# (alpha, beta, gamma at their thesis starts) share the field with three opponents that start in
# the other half facing the robots' half, and roam it under the same planner with the robots'
# parameters (keys of opponents left out take the values of robots). The opponents have no world
# model and send no messages; everything else is the thesis world.
opponents:
  team:
    - {name: opp1, start: [3, 0, 3.141592653589793]}
    - {name: opp2, start: [3, 1.5, 3.141592653589793]}
    - {name: opp3, start: [3, -1.5, 3.141592653589793]}
