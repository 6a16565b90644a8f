# nav::can — CAN transports (socketcan, slcan, cannelloni UDP, candump logs, in-process
# loopback), drive protocols behind WheelDrives (ODrive CAN Simple, CiA 402), the drive
# configuration; the drive interface and its supervisor are nav::drive. See docs/can.md.
nav_library(can
  SOURCES
    src/frame.cpp src/loopback.cpp src/slcan.cpp src/cannelloni.cpp src/socketcan.cpp
    src/candump_log.cpp src/bus_spec.cpp src/wheel_drives.cpp src/drive_config.cpp
    src/odrive.cpp src/odrive_sim.cpp src/cia402.cpp src/lossy_bus.cpp src/faulty_bus.cpp
    src/mapped.cpp
    src/cia402_sim.cpp src/sim_drive_side.cpp src/bus_health.cpp src/slcan_adapter.cpp
  DEPS nav::core nav::drive
  PRIVATE_DEPS nav::yamlio yaml-cpp)
