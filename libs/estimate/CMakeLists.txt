# nav::estimate: the pose filter (EKF on x, y, θ from odometry and absolute measurements) and the
# opponent tracker (constant-velocity Kalman filters); fixed-size Eigen, no allocation after
# construction. The project's first Eigen user. See docs/sensing.md.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
nav_library(estimate
  SOURCES src/pose_filter.cpp src/tracker.cpp
  DEPS nav::geometry Eigen3::Eigen)
