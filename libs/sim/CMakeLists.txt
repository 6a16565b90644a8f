# nav::sim: the differential-drive robot model for closed-loop runs, and its WheelDrives face.
nav_library(sim
  SOURCES src/robot_model.cpp
  DEPS nav::geometry nav::can)
