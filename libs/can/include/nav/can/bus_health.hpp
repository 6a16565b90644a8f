#pragma once
// Bus health as the tools report it: frames received, malformed inputs (count and the first
// reason), error frames, cannelloni sequence gaps, overflows, bus-off. fold_bus_events counts
// one poll's batch (no allocation: the control cycle calls it); describe_bus_health makes the
// summary text (allocates: for the end of a run).

#include <string>
#include <vector>

#include "nav/can/bus.hpp"
#include "nav/can/wheel_drives.hpp"

namespace nav::can {

/// Adds a poll's frames and events to `health`.
void fold_bus_events(BusHealth& health, const RxBatch& batch) noexcept;

/// `udp0: bus health: 1234 frames received, 80 malformed (first: op code is not DATA), 0 error
/// frames, 2 sequence gaps (5 datagrams missing)` — overflows, error-passive, bus-off, adapter
/// errors and a lost device only when they happened.
std::string describe_bus_health(const std::string& bus_name, const BusHealth& health);

/// What is new between two snapshots worth a line at once: the first malformed input (with its
/// reason), the first error frame, the first sequence gap (later ones are only counted). Empty
/// (no allocation) when there is nothing new.
std::vector<std::string> bus_health_news(const BusHealth& before, const BusHealth& now,
                                         const std::string& bus_name);

}  // namespace nav::can
