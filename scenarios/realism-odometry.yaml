# Realism feature 2: wheel odometry. Odometry measures the motion the wheels were driven through
# instead of the true displacement, so a robot that is blocked or pushed gets odometry that lies
# (slip). With the thesis's kinematic robots that only happens in the step of a collision stop;
# with dynamic robots (realism-dynamics.yaml) pushes make it lie for as long as they last.
sensors:
  odometry:
    source: wheels
