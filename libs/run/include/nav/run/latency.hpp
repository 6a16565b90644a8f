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

  /// Without compensation (count() == 0), the wheel speeds a cycle starts from: the last
  /// command sent, where it is within one cycle's change (acceleration × period) of `measured`,
  /// else the nearest speed that is. Over a real link the drives' reports trail the setpoints
  /// by a cycle or two (the encoder estimate is sent periodically, a lost frame repeats the one
  /// before); a window started from such a stale reading braked at about 65 % of the limit in
  /// the e2e runs over a lossy link, overshot a goal by 76 mm and then touched the table edge.
  /// A wheel that does not follow its setpoint keeps the reading's say.
  dwa::WheelSpeeds lag_free(dwa::WheelSpeeds measured, const dwa::RobotLimits& limits) const;

  /// The command sent this cycle joins the queue; the oldest leaves (it acts now).
  void push(dwa::WheelSpeeds sent);

 private:
  std::array<dwa::WheelSpeeds, kCapacity> queue_{};  ///< oldest first
  std::size_t count_ = 0;
  dwa::WheelSpeeds last_{0.0, 0.0};  ///< the command pushed last
};

}  // namespace nav::run
