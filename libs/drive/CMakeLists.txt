# nav::drive — the transport-free drive interface: WheelDrives (setpoints out, odometry back),
# the DriveSupervisor safety state machine, DriveSession (the per-cycle drive step) and the
# monotonic time every measurement carries. nav::can implements it over CAN, nav::sim in-process.
nav_library(drive
  SOURCES src/wheel_drives.cpp src/supervisor.cpp src/drive_session.cpp
  DEPS nav::core)
