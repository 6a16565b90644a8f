# nav::can — CAN transports (socketcan, slcan, cannelloni UDP, candump logs, in-process
# loopback), drive protocols behind WheelDrives (ODrive CAN Simple, CiA 402), the drive
# configuration and the DriveSupervisor safety state machine. See docs/can.md.
nav_library(can
  SOURCES
    src/frame.cpp src/loopback.cpp src/slcan.cpp src/cannelloni.cpp src/socketcan.cpp
    src/candump_log.cpp src/bus_spec.cpp src/wheel_drives.cpp src/drive_config.cpp
    src/odrive.cpp src/odrive_sim.cpp src/cia402.cpp src/supervisor.cpp src/lossy_bus.cpp src/faulty_bus.cpp
    src/mapped.cpp src/drive_session.cpp
    src/cia402_sim.cpp src/bus_health.cpp src/slcan_adapter.cpp
  DEPS nav::core
  PRIVATE_DEPS nav::yamlio yaml-cpp)
