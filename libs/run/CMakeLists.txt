# nav::run: the run loop of nav-run and its parts, each in its own file: the leg follower, the
# mission's shapes and NFs, the sensor feeds, odometry, latency compensation, opponents, true
# clearance, cycle clocks, missions, opponent scripts and parameters, and the feasibility check of
# starts and goals before the robot moves. Runtime code: no CGAL; YAML only for the
# input files, at start-up.
nav_library(run
  SOURCES src/inputs.cpp src/runner.cpp src/realtime_clock.cpp src/simulated.cpp
          src/leg_follower.cpp src/shapes.cpp src/latency.cpp src/opponents.cpp src/clearance.cpp
          src/sensor_feed.cpp src/feasibility.cpp src/match_signals.cpp
  DEPS nav::dwa nav::planning nav::drive nav::can nav::sim nav::map nav::trajectory nav::estimate
       nav::sensing
  PRIVATE_DEPS nav::yamlio)
