# nav::sim: the differential-drive robot model for closed-loop runs, its face on the drive layer
# (ModelDrives) and the ground truth it reveals. No CAN: nav-sim's drive side is in nav::can.
nav_library(sim
  SOURCES src/robot_model.cpp
  DEPS nav::geometry nav::drive)
