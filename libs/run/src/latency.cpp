#include "nav/run/latency.hpp"

#include <algorithm>
#include <cmath>

#include "nav/geometry/kinematics.hpp"

namespace nav::run {

CommandsInFlight::CommandsInFlight(double latency_s, double cycle_s)
    : count_(std::min<std::size_t>(
          kCapacity, static_cast<std::size_t>(std::lround(std::max(0.0, latency_s) / cycle_s)))) {}

void CommandsInFlight::predict(geometry::Pose& pose, dwa::WheelSpeeds& speeds,
                               const dwa::RobotLimits& limits) const {
  constexpr int kSteps = 4;
  const double h = limits.cycle_s / kSteps;
  const double dv = limits.wheels.max_accel_mm_s2 * h;
  for (std::size_t i = 0; i < count_; ++i) {
    for (int k = 0; k < kSteps; ++k) {
      const double l0 = speeds.left_mm_s, r0 = speeds.right_mm_s;
      speeds.left_mm_s = std::clamp(queue_[i].left_mm_s, l0 - dv, l0 + dv);
      speeds.right_mm_s = std::clamp(queue_[i].right_mm_s, r0 - dv, r0 + dv);
      pose = geometry::advance_wheels(pose, 0.5 * (l0 + speeds.left_mm_s) * h,
                                      0.5 * (r0 + speeds.right_mm_s) * h, limits.wheel_base_mm);
    }
  }
}

dwa::WheelSpeeds CommandsInFlight::lag_free(dwa::WheelSpeeds measured,
                                            const dwa::RobotLimits& limits) const {
  const double dv = limits.wheels.max_accel_mm_s2 * limits.cycle_s;
  return {std::clamp(last_.left_mm_s, measured.left_mm_s - dv, measured.left_mm_s + dv),
          std::clamp(last_.right_mm_s, measured.right_mm_s - dv, measured.right_mm_s + dv)};
}

void CommandsInFlight::push(dwa::WheelSpeeds sent) {
  last_ = sent;
  if (count_ == 0) return;
  for (std::size_t i = 0; i + 1 < count_; ++i) queue_[i] = queue_[i + 1];
  queue_[count_ - 1] = sent;
}

}  // namespace nav::run
