# nav::sensing: the live sensors' messages (pose, robots), the `tablenav-sensors/1` file, the
# UDP JSON endpoint (a non-allocating parser), the CAN sensor frames (the mapped drives' signal
# codec) and the simulated localisation source and detector. See docs/sensing.md.
nav_library(sensing
  SOURCES src/json_codec.cpp src/udp.cpp src/sensors_config.cpp src/can_codec.cpp
          src/sim_sensors.cpp src/sensor_tap_bus.cpp
  DEPS nav::estimate nav::can nav::yamlio nav::core)
