#pragma once
// Differential-drive kinematics shared by the odometry, the simulated robot and the latency
// prediction: angle wrapping and the pose step of an arc. One definition, so the robot's belief
// and the simulated truth move by the same rule.

#include <cmath>
#include <numbers>

#include "nav/geometry/vec2.hpp"

namespace nav::geometry {

/// Into [-pi, pi]: the same value as std::remainder(a, 2 pi), cheaper for angles within a few
/// turns of the interval (differences of headings, one step's turn); NaN stays NaN.
inline double wrap_angle(double a) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  if (!(std::abs(a) <= 3.0 * std::numbers::pi)) return std::remainder(a, two_pi);  // far, or NaN
  // Exact subtraction (Sterbenz): the result equals std::remainder's.
  if (a > std::numbers::pi) a -= two_pi;
  if (a < -std::numbers::pi) a += two_pi;
  return a;
}

/// The pose after the fulcrum travels ds_mm along an arc that turns the heading by dtheta_rad
/// (exact for constant wheel speeds: the chord |ds|·sinc(dθ/2) along the mean heading);
/// the heading is wrapped.
inline Pose advance_arc(const Pose& pose, double ds_mm, double dtheta_rad) {
  const double mid = pose.theta_rad + 0.5 * dtheta_rad;
  const double chord = std::abs(dtheta_rad) > 1e-12
                           ? ds_mm * std::sin(0.5 * dtheta_rad) / (0.5 * dtheta_rad)
                           : ds_mm;
  return {pose.x_mm + chord * std::cos(mid), pose.y_mm + chord * std::sin(mid),
          wrap_angle(pose.theta_rad + dtheta_rad)};
}

/// The pose after the left and right wheels travel left_mm and right_mm (+ forward).
inline Pose advance_wheels(const Pose& pose, double left_mm, double right_mm,
                           double wheel_base_mm) {
  return advance_arc(pose, 0.5 * (left_mm + right_mm), (right_mm - left_mm) / wheel_base_mm);
}

}  // namespace nav::geometry
