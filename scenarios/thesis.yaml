# The thesis world (SPEC.md §1-§3): a 9 m x 6 m KRI wheeled-soccer field walled 1 m outside its
# lines, three robots driven by a random target-pose planner, a random-walk ball, odometry,
# compass and vision every 30 ms, and the two-state network. Values the thesis does not give are
# SPEC.md's documented defaults (angular limits, robot and ball radii, compass sigma, miss
# probability, landmark set, switching rate). This is the default scenario of every command;
# `wmsim validate scenarios/thesis.yaml` prints it fully resolved.
seed: 1                                   # master seed of every random stream
duration: 180                             # simulated time of the run, s
period: 0.03                              # period of sensors, world models and reports, s
physics_step: 0.005                       # physics time step, s; divides the period
field:                                    # the field and its walls
  length: 9                               # field length along x, m
  width: 6                                # field width along y, m
  wall_margin: 1                          # distance from the field lines out to the walls, m
robots:                                   # the team and its motion
  dynamics: kinematic                     # kinematic: follow the planner exactly (thesis); dynamic: bodies with mass driven by forces
  behaviour: roam                         # roam: random target poses (thesis); play: also chase and kick the ball
  radius: 0.25                            # robot radius, m
  mass: 20                                # robot mass, kg
  max_speed: 2                            # speed limit of the planner, m/s
  max_acceleration: 1.5                   # acceleration limit of the planner, m/s^2
  max_angular_speed: 3                    # yaw-rate limit, rad/s
  max_angular_acceleration: 6             # yaw-acceleration limit, rad/s^2
  planner:                                # the random target-pose planner
    target_margin: 0.5                    # targets keep this far from the walls, beyond the radius, m
    position_tolerance: 0.05              # distance at which a target counts as reached, m
    heading_tolerance: 0.05               # heading error at which a target counts as reached, rad
    max_leg_time: 15                      # a target not reached in this time is replaced, s
    escape_distance: 1.5                  # length of the leg drawn after a collision, m
    chase_probability: 0.5                # behaviour play: chance that a new leg goes for the ball
    kick_speed_min: 2                     # behaviour play: slowest kick, m/s
    kick_speed_max: 6                     # behaviour play: fastest kick, m/s
  team:                                   # the robots, in order; 1 to 64 of them
    - {name: alpha, start: [-2, 0, 0]}
    - {name: beta, start: [1, 1.5, -1.5707963267948966]}
    - {name: gamma, start: [1, -1.5, 1.5707963267948966]}
ball:                                     # the ball
  model: random_walk                      # random_walk (thesis) or physical (rolling resistance, kicks)
  rolling_deceleration: 0.5               # physical ball: deceleration by rolling resistance, m/s^2
  radius: 0.11                            # ball radius, m
  mass: 0.45                              # ball mass, kg
  acceleration_variance: 0.16             # variance of each velocity increment per second of period, (m/s)^2/s
  max_speed: 2                            # ball speed cap, m/s
  restitution: 0.8                        # restitution of the ball's contacts
  start: [0, 0]                           # initial position [x, y], m
  start_velocity: [0, 0]                  # initial velocity [vx, vy], m/s
sensors:                                  # each robot's sensors
  odometry:                               # odometry: displacement since the previous period
    source: truth                         # truth: the true displacement (thesis); wheels: the commanded wheel motion, which slips
    variance_per_metre: 0.02              # noise variance of dx and dy per metre of true displacement, m^2/m
    variance_per_radian: 0.02             # noise variance of dtheta per radian of true rotation, rad^2/rad
  compass:                                # compass: absolute heading
    sigma: 0.05                           # standard deviation of the heading reading, rad
  vision:                                 # vision of landmarks, ball and teammates
    range: 4                              # vision range, m
    miss_probability: 0.05                # probability that a visible object is missed
    variance_along: 0.0036                # noise variance along the line of sight per metre of distance, m^2/m
    variance_across: 0.0009               # noise variance across the line of sight per metre of distance, m^2/m
    occlusion: true                       # robots and the ball hide what is behind them
    landmarks:                            # static landmark points [x, y] in the field, m
      - [-4.5, -3]
      - [-4.5, 3]
      - [4.5, -3]
      - [4.5, 3]
      - [0, -3]
      - [0, 3]
      - [0, -1]
      - [0, 1]
      - [-4.5, -2]
      - [-4.5, 2]
      - [-3.5, -2]
      - [-3.5, 2]
      - [4.5, -2]
      - [4.5, 2]
      - [3.5, -2]
      - [3.5, 2]
network:                                  # the network between teammates
  condition: good                         # network condition: good 80 %, medium 50 %, bad 20 % of time in the good state, or custom (good_fraction)
  good_fraction: 0.8                      # stationary fraction of time in the good state when condition is custom
  mean_bad_dwell: 1                       # mean time spent in the bad state, s
  links: shared                           # one hidden state shared by all links, or one per link
  good:                                   # the good state
    latency_min: 0.02                     # minimum latency (gamma shift), s
    latency_mean: 0.035                   # mean latency, s; must exceed latency_min
    latency_sd: 0.01                      # standard deviation of latency, s
    loss: 0.05                            # loss probability
  bad:                                    # the bad state
    latency_min: 0.15                     # minimum latency (gamma shift), s
    latency_mean: 0.3                     # mean latency, s; must exceed latency_min
    latency_sd: 0.1                       # standard deviation of latency, s
    loss: 0.65                            # loss probability
estimators:                               # each robot's world model
  variant: T                              # world-model variant (SPEC §5)
evaluation:                               # how estimates are scored
  inertia_ratio: 0.4                      # I/M of the robot in units of radius^2, for pose and twist errors
