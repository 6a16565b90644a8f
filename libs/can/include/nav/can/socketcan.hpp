#pragma once
// SocketCAN (CAN_RAW) on the robot: per-node receive filters, error frames (bus-off,
// controller state, restarts), ENOBUFS as a transient send failure, kernel receive timestamps
// mapped onto the monotonic clock.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "nav/can/bus.hpp"

namespace nav::can {

/// Accept a frame when (frame.id & mask) == (id & mask); `extended` selects the id width.
struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
  bool extended = false;
};

struct SocketCanOptions {
  std::string interface = "can0";
  std::vector<CanFilter> filters;  ///< empty: receive everything
  bool receive_own_frames = false;
};

/// Opens and binds a CAN_RAW socket. Throws nav::Error with a clear message when the kernel
/// has no CAN support (EAFNOSUPPORT), the interface does not exist or is down.
std::unique_ptr<Bus> open_socketcan(const SocketCanOptions& options);

}  // namespace nav::can
