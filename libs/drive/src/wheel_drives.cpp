#include "nav/drive/wheel_drives.hpp"

namespace nav::drive {

const char* to_string(SendStatus status) {
  switch (status) {
    case SendStatus::ok:
      return "ok";
    case SendStatus::would_block:
      return "would_block";
    case SendStatus::bus_off:
      return "bus_off";
    case SendStatus::io_error:
      return "io_error";
    case SendStatus::invalid:
      return "invalid";
  }
  return "?";
}

const char* to_string(AxisStatus status) {
  switch (status) {
    case AxisStatus::unknown:
      return "unknown";
    case AxisStatus::idle:
      return "idle";
    case AxisStatus::enabling:
      return "enabling";
    case AxisStatus::enabled:
      return "enabled";
    case AxisStatus::fault:
      return "fault";
  }
  return "?";
}

const char* to_string(EnableStatus status) {
  switch (status) {
    case EnableStatus::in_progress:
      return "in_progress";
    case EnableStatus::enabled:
      return "enabled";
    case EnableStatus::failed:
      return "failed";
  }
  return "?";
}

}  // namespace nav::drive
