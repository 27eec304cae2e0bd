# World-model estimators: depend on core only (STYLE lesson 1), so they could run on a robot.
add_library(wmsim_estimators
  normal_sampler.cpp
  particles.cpp
  landmark_model.cpp
  odometry_localizer.cpp
  pose_pf.cpp
  pose_twist_pf.cpp
  pose_twist_ekf.cpp
  ball_kf.cpp
  ball_retrodiction.cpp
  ball_imm.cpp
  ball_pf.cpp
  teammate_pf.cpp
  teammate_kf.cpp
  localizers.cpp
  ball_trackers.cpp
  ball_fusion.cpp
  teammate_trackers.cpp
  opponent_tracker.cpp
  registry.cpp
  world_model.cpp
)
target_link_libraries(wmsim_estimators PUBLIC wmsim_model Eigen3::Eigen)
# The particle loops gain about 7 % fewer instructions at -O3 (vectorized copies and means;
# docs/performance.md); no fast-math, so results stay IEEE-exact. -fno-trapping-math only lets
# the compiler evaluate both sides of a select (the weights' exp loops then vectorize): nothing
# here reads the floating-point exception flags, and every value is computed as before.
target_compile_options(wmsim_estimators PRIVATE $<$<CONFIG:Release>:-O3> -fno-trapping-math)
