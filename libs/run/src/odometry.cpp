#include "nav/run/odometry.hpp"

#include <cmath>
#include <numbers>

namespace nav::run {

void Odometry::update(double left_mm, double right_mm) {
  if (!anchored_) {
    hold(left_mm, right_mm);
    return;
  }
  const double dl = left_mm - left_mm_, dr = right_mm - right_mm_;
  left_mm_ = left_mm;
  right_mm_ = right_mm;
  const double ds = 0.5 * (dl + dr);
  const double dth = (dr - dl) / wheel_base_mm_;
  // Midpoint rule on the arc: exact for constant wheel speeds within the step.
  const double mid = pose_.theta_rad + 0.5 * dth;
  const double chord = std::abs(dth) > 1e-12 ? ds * std::sin(0.5 * dth) / (0.5 * dth) : ds;
  pose_.x_mm += chord * std::cos(mid);
  pose_.y_mm += chord * std::sin(mid);
  pose_.theta_rad = std::remainder(pose_.theta_rad + dth, 2.0 * std::numbers::pi);
}

}  // namespace nav::run
