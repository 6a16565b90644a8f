#include "nav/run/odometry.hpp"

#include "nav/geometry/kinematics.hpp"

namespace nav::run {

void Odometry::update(double left_mm, double right_mm) {
  if (!anchored_) {
    hold(left_mm, right_mm);
    return;
  }
  const double dl = left_mm - left_mm_, dr = right_mm - right_mm_;
  left_mm_ = left_mm;
  right_mm_ = right_mm;
  pose_ = geometry::advance_wheels(pose_, dl, dr, wheel_base_mm_);
}

}  // namespace nav::run
