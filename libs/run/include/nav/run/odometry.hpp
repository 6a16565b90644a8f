#pragma once
// Dead reckoning from the wheel encoders: what the robot believes its pose is.

#include "nav/geometry/vec2.hpp"

namespace nav::run {

class Odometry {
 public:
  Odometry(double wheel_base_mm, const geometry::Pose& start)
      : wheel_base_mm_(wheel_base_mm), pose_(start) {}

  /// Folds in absolute encoder readings (mm of wheel travel). The first call only anchors.
  void update(double left_mm, double right_mm);
  /// Re-anchors on the current readings without moving (pose integration is off while the
  /// feedback is not trusted).
  void hold(double left_mm, double right_mm) {
    left_mm_ = left_mm;
    right_mm_ = right_mm;
    anchored_ = true;
  }
  const geometry::Pose& pose() const { return pose_; }

 private:
  double wheel_base_mm_;
  geometry::Pose pose_;
  double left_mm_ = 0.0, right_mm_ = 0.0;
  bool anchored_ = false;
};

}  // namespace nav::run
