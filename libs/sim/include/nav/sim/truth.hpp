#pragma once
// What only a simulation knows: where the robot truly is and how fast its wheels truly turn.
// The run loop logs it and measures the true clearance with it; on a real robot there is none
// (the loop then logs its estimate).

#include "nav/geometry/vec2.hpp"

namespace nav::sim {

class GroundTruth {
 public:
  virtual ~GroundTruth() = default;
  virtual geometry::Pose true_pose() const = 0;
  /// Wheel surface speed (mm/s, + forward); 0 left, 1 right.
  virtual double wheel_speed_mm_s(int wheel) const = 0;
};

}  // namespace nav::sim
