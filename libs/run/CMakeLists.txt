# nav::run: the run loop of nav-run (odometry, missions, opponents, parameters, the loop itself).
# Runtime code: no CGAL; YAML only for the input files, at start-up.
nav_library(run
  SOURCES src/odometry.cpp src/inputs.cpp src/runner.cpp src/realtime_clock.cpp src/simulated.cpp
  DEPS nav::dwa nav::planning nav::can nav::sim nav::map
  PRIVATE_DEPS nav::yamlio)
