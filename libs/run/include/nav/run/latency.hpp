#pragma once
// Latency compensation: a setpoint sent now acts latency_s later, so the controller plans from
// where the robot will be then, driving the commands already on their way (each holds for one
// cycle; the wheels follow it no faster than the acceleration limit). Fixed capacity, no
// allocation.

#include <array>
#include <cstddef>

#include "nav/dwa/controller.hpp"
#include "nav/geometry/vec2.hpp"

namespace nav::run {

class CommandsInFlight {
 public:
  static constexpr std::size_t kCapacity = 16;

  /// round(latency_s / cycle_s) commands in flight, at most kCapacity.
  CommandsInFlight(double latency_s, double cycle_s);

  std::size_t count() const { return count_; }

  /// Moves `pose` and `speeds` forward over the commands in flight.
  void predict(geometry::Pose& pose, dwa::WheelSpeeds& speeds,
               const dwa::RobotLimits& limits) const;

  /// The command sent this cycle joins the queue; the oldest leaves (it acts now).
  void push(dwa::WheelSpeeds sent);

 private:
  std::array<dwa::WheelSpeeds, kCapacity> queue_{};  ///< oldest first
  std::size_t count_ = 0;
};

}  // namespace nav::run
