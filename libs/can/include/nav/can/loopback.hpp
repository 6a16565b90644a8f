#pragma once
// In-process bus pair: what one end sends the other receives. Backs `--bus sim` (nav-run and
// the simulated drives in one process) and the protocol tests. Each direction is a fixed ring
// (no allocation after construction); a full ring makes try_send return would_block, like a
// full kernel queue. Thread-safe, and each end has an eventfd so it fits an event loop.

#include <functional>
#include <memory>
#include <utility>

#include "nav/can/bus.hpp"

namespace nav::can {

struct LoopbackOptions {
  std::size_t capacity = 1024;  ///< frames queued per direction before would_block
  /// Time stamped on every frame sent; empty: the monotonic clock. Simulations in simulated
  /// time give their clock so frame ages are in that time.
  std::function<MonoTime()> clock{};
};

/// Two connected ends, `first` and `second`.
std::pair<std::unique_ptr<Bus>, std::unique_ptr<Bus>> make_loopback_pair(
    const LoopbackOptions& options = {});

}  // namespace nav::can
