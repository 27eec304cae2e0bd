# The thesis world (docs/thesis.md §1-§3): a 9 m x 6 m KRI wheeled-soccer field walled 1 m outside its
# lines, three robots driven by a random target-pose planner, a random-walk ball, odometry,
# compass and vision every 30 ms, and the two-state network. Values the thesis does not give are
# docs/thesis.md's stated defaults (angular limits, robot and ball radii, compass sigma, miss
# probability, landmark set, switching rate). This is the default scenario of every command;
# `wmsim validate scenarios/thesis.yaml` prints it fully resolved.
# The estimators section holds the defaults chosen where the thesis gives no value; the reasons
# and the measurements behind them are next to each default in model/estimator_params.hpp and in
# docs/performance.md (particle counts).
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
    scale: 1                              # factor on the translation odometry reads (1: none; 1.03: 3 % too long)
    variance_per_metre: 0.02              # noise variance of dx and dy per metre of true displacement, m^2/m
    variance_per_radian: 0.02             # noise variance of dtheta per radian of true rotation, rad^2/rad
  compass:                                # compass: absolute heading
    sigma: 0.05                           # standard deviation of the heading reading, rad
    bias: 0                               # constant error added to every heading reading, rad
  vision:                                 # vision of landmarks, ball and teammates
    range: 4                              # vision range, m
    miss_probability: 0.05                # probability that a visible object is missed
    variance_along: 0.0036                # noise variance along the line of sight per metre of distance, m^2/m
    variance_across: 0.0009               # noise variance across the line of sight per metre of distance, m^2/m
    occlusion: true                       # robots and the ball hide what is behind them
    team_misread_probability: 0           # probability that vision reads a robot's team colour wrong
    outlier_probability: 0                # probability that a detection is an outlier, its noise outlier_scale times wider
    outlier_scale: 10                     # factor on an outlier's noise standard deviation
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
  variant: T                              # world-model variant (docs/thesis.md §5)
  localization: preset                    # own localization, overriding the variant's
  ball: preset                            # ball estimator, overriding the variant's
  teammates: preset                       # teammate estimator, overriding the variant's
  opponents: gnn                          # opponent tracker (every built-in variant's: gnn; none tracks nothing)
  time_compensation: preset               # prediction of every estimate to the report time, overriding the variant's
  ball_walls: preset                      # ball predictions bounce off the walls, overriding the variant's
  ball_wall_restitution: 1                # share of the speed across a wall that a predicted bounce keeps (0: the ball stops there)
  sensor_model:                           # the estimators' assumed sensor noise
    vision_variance_along: 0.0036         # assumed vision noise variance along the line of sight per metre of distance, m^2/m
    vision_variance_across: 0.0009        # assumed vision noise variance across the line of sight per metre of distance, m^2/m
    vision_variance_floor: 0.000001       # variance added along and across, m^2
    vision_range: 4                       # assumed vision range, m
    field_of_view: 6.283185307179586      # assumed field of view centred on the heading, rad
    odometry_variance_per_metre: 0.02     # assumed odometry variance of dx and dy per metre of displacement, m^2/m
    odometry_variance_per_radian: 0.02    # assumed odometry variance of dtheta per radian of rotation, rad^2/rad
    odometry_variance_floor: 0.001        # odometry variance added to every component, m^2 (rad^2)
    compass_sigma: 0.05                   # assumed compass standard deviation, rad
  pose_pf:                                # pose particle filter (AMCL)
    particles: 150                        # number of particles
    alpha: 4                              # weight of the landmark log-likelihood
    beta: 1                               # weight of the compass log-likelihood
    motion_noise_scale: 1                 # factor on the assumed odometry variance in the motion model
    initial_sigma_xy: 0.05                # spread of the initial particles around the initial pose, m
    initial_sigma_theta: 0.05             # spread of the initial particles' heading, rad
    recovery:                             # AMCL recovery by random particles around the mean
      slow_rate: 0.001                    # rate at which w_slow follows the average weight, per update (0: no recovery)
      fast_rate: 0.1                      # rate at which w_fast follows the average weight, per update
      sigma_xy: 1                         # standard deviation of a recovery particle's position around the mean, m
      sigma_theta: 0.3                    # standard deviation of its heading around the mean, rad
      sigma_v: 0.5                        # standard deviation of its velocity around the mean, m/s
      sigma_omega: 1                      # standard deviation of its yaw rate around the mean, rad/s
      max_probability: 0.3                # largest probability of replacing a particle in one update
  pose_twist_pf:                          # pose + twist particle filter
    particles: 200                        # number of particles
    alpha: 2                              # weight of the landmark log-likelihood
    beta: 1                               # weight of the compass log-likelihood
    gamma: 0.5                            # weight of the odometry log-likelihood
    linear_acceleration_sigma: 2          # random-walk intensity of the body velocity, m/s^2 (variance sigma^2 dt)
    angular_acceleration_sigma: 3         # random-walk intensity of the yaw rate, rad/s^2
    initial_sigma_xy: 0.05                # spread of the initial particles around the initial pose, m
    initial_sigma_theta: 0.05             # spread of the initial particles' heading, rad
    initial_sigma_v: 0.1                  # spread of the initial particles' velocity around zero, m/s
    initial_sigma_omega: 0.1              # spread of the initial particles' yaw rate around zero, rad/s
    recovery:                             # AMCL recovery by random particles around the mean
      slow_rate: 0.001                    # rate at which w_slow follows the average weight, per update (0: no recovery)
      fast_rate: 0.1                      # rate at which w_fast follows the average weight, per update
      sigma_xy: 1                         # standard deviation of a recovery particle's position around the mean, m
      sigma_theta: 0.3                    # standard deviation of its heading around the mean, rad
      sigma_v: 0.5                        # standard deviation of its velocity around the mean, m/s
      sigma_omega: 1                      # standard deviation of its yaw rate around the mean, rad/s
      max_probability: 0.3                # largest probability of replacing a particle in one update
    kld:                                  # KLD-sampling of pose_twist_pf_kld: the particle count adapts to the spread
      min_particles: 50                   # fewest particles KLD-sampling resamples to
      max_particles: 200                  # most particles KLD-sampling resamples to (and the initial count); at least min_particles
      bin_xy: 0.2                         # edge of a histogram bin in x and y, m
      bin_theta: 0.2                      # width of a histogram bin in heading, rad
      error: 0.05                         # bound epsilon on the Kullback-Leibler divergence between the sample and the true distribution
      quantile: 0.99                      # probability 1 - delta that the divergence stays below the error; z is its standard normal quantile
  pose_twist_ekf:                         # pose + twist extended Kalman filter (initial spread: pose_twist_pf's)
    linear_acceleration_sigma: 1          # random-walk intensity of the body velocity, m/s^2 (variance sigma^2 dt)
    angular_acceleration_sigma: 3         # random-walk intensity of the yaw rate, rad/s^2
    vision_weight: 0.5                    # weight of a landmark sighting: its assumed vision variance is divided by it (0: landmarks unused)
    compass_weight: 1                     # weight of the compass: its assumed variance is divided by it (0: unused)
    odometry_weight: 1                    # weight of the odometry: its assumed variance is divided by it (0: unused)
    gate: 9.21                            # largest squared Mahalanobis distance of a sighting to the landmark it is associated with
    association_margin: 1                 # landmarks farther from the estimated position than a sighting's distance plus this are not tried, m
  ball_kf:                                # ball Kalman filter
    process_noise: 0.16                   # white-noise acceleration intensity q, (m/s)^2/s
    measurement_sigma: 0.1                # standard deviation of a ball position measurement, m
    initial_velocity_sigma: 1             # velocity standard deviation at the first sighting, m/s
    observer_variance: 0.003              # isotropic variance added to the vision noise of a sighting for the observer's pose error (vision-noise filters), m^2
  ball_pf:                                # ball particle filter
    particles: 100                        # number of particles
    process_noise: 0.64                   # random-walk intensity of the velocity q, (m/s)^2/s
    initial_velocity_sigma: 0.5           # velocity spread at the first sighting, m/s
    observer_variance: 0.01               # isotropic variance added to the vision noise for the observer's pose error, m^2
    unseen_inside_weight: 0.3             # weight of particles in view of an observer that did not see the ball (outside: 1)
    restart_log_likelihood: -50           # a sighting less likely than this for every particle restarts the filter
    recovery:                             # recovery by random particles around the mean
      slow_rate: 0.001                    # rate at which w_slow follows the average weight, per update (0: no recovery)
      fast_rate: 0.1                      # rate at which w_fast follows the average weight, per update
      sigma_xy: 0.3                       # standard deviation of a recovery particle's position around the mean, m
      sigma_theta: 0                      # standard deviation of its heading around the mean, rad
      sigma_v: 0.5                        # standard deviation of its velocity around the mean, m/s
      sigma_omega: 0                      # standard deviation of its yaw rate around the mean, rad/s
      max_probability: 0.3                # largest probability of replacing a particle in one update
  ball_imm:                               # interacting multiple model ball filter (oosm_imm)
    q_roll: 0.05                          # white-noise acceleration intensity of the rolling mode, (m/s)^2/s
    q_kick: 80                            # white-noise acceleration intensity of the kicked or bounced mode, (m/s)^2/s
    rate_to_kick: 0.1                     # rate of switching from rolling to kicked, 1/s
    rate_to_roll: 5                       # rate of switching from kicked to rolling, 1/s
    initial_kick_probability: 0.1         # probability of the kicked mode at the first sighting
  teammate_pf:                            # vision-corrected teammate particle filter
    particles: 50                         # number of particles per teammate
    linear_acceleration_sigma: 1          # random-walk intensity of the body velocity, m/s^2
    angular_acceleration_sigma: 3         # random-walk intensity of the yaw rate, rad/s^2
    broadcast_sigma_xy: 0.03              # assumed error of a broadcast position, m
    broadcast_sigma_theta: 0.05           # assumed error of a broadcast heading, rad
    broadcast_sigma_v: 0.3                # assumed error of a broadcast velocity, m/s
    broadcast_sigma_omega: 0.5            # assumed error of a broadcast yaw rate, rad/s
    observer_variance: 0.004              # isotropic variance added to the vision noise of a sighting, m^2
    assignment_gate: 1                    # largest distance between a sighting and the identity it is assigned to, m
    restart_log_likelihood: -50           # a broadcast less likely than this for every particle restarts the filter
    recovery:                             # recovery by random particles around the mean
      slow_rate: 0.001                    # rate at which w_slow follows the average weight, per update (0: no recovery)
      fast_rate: 0.1                      # rate at which w_fast follows the average weight, per update
      sigma_xy: 0.3                       # standard deviation of a recovery particle's position around the mean, m
      sigma_theta: 0.1                    # standard deviation of its heading around the mean, rad
      sigma_v: 0.3                        # standard deviation of its velocity around the mean, m/s
      sigma_omega: 0.5                    # standard deviation of its yaw rate around the mean, rad/s
      max_probability: 0.3                # largest probability of replacing a particle in one update
  history:                                # out-of-sequence history of the OOSM filters
    max_count: 16                         # number of measurements kept for late data (M)
    max_age: 1                            # age behind the newest measurement after which entries are dropped, s
  opponent_tracker:                       # the opponent tracker gnn
    process_noise: 2                      # white-noise acceleration intensity q of a track, (m/s)^2/s
    initial_velocity_sigma: 1             # velocity standard deviation of a new track, m/s
    observer_variance: 0.004              # isotropic variance added to the vision noise of a sighting for the observer's pose error, m^2
    gate: 9.21                            # largest squared Mahalanobis distance of a sighting to the track it updates
    confirm_hits: 2                       # M of M-of-N confirmation: hits needed ...
    confirm_looks: 3                      # N of M-of-N confirmation: ... within this many looks in view
    delete_misses: 6                      # consecutive looks in view without a hit that delete a track
    miss_sigma: 0.3                       # a look that misses a track counts only while the track's position standard deviation is below this, m
    max_coast: 1.5                        # time without any update that deletes a track, s
    tentative_coast: 0.5                  # time without a hit that deletes a tentative track, s
    max_lag: 1                            # late sightings older than this behind a track are dropped, s
    use_teammates: true                   # take the teammates' broadcast opponent sightings (false: the own only)
    late: retrodict                       # a sighting older than its track: retrodict (one-step out-of-sequence update) or as_current (taken as if made now)
evaluation:                               # how estimates are scored
  inertia_ratio: 0.4                      # I/M of the robot in units of radius^2, for pose and twist errors
  gospa:                                  # how the opponents' tracks are scored as a set (GOSPA, OSPA)
    cutoff: 1                             # GOSPA's and OSPA's cut-off c, m
    order: 2                              # GOSPA's and OSPA's order p
events: []                                # scripted faults: teleports and hidden objects
