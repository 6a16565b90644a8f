#include "nav/collision/motion.hpp"

#include <cmath>

namespace nav::collision {

using geometry::Pose;
using geometry::Vec2;

Motion straight_motion(const Pose& start, bool backward) {
  Motion m;
  m.kind = Motion::Kind::straight;
  m.start = start;
  m.direction = backward ? -1.0 : 1.0;
  return m;
}

Motion arc_motion(const Pose& start, double curvature_per_mm, bool backward) {
  Motion m = straight_motion(start, backward);
  if (curvature_per_mm != 0) {
    m.kind = Motion::Kind::arc;
    m.curvature_per_mm = curvature_per_mm;
  }
  return m;
}

Motion turn_in_place_motion(const Pose& start, bool counter_clockwise) {
  Motion m;
  m.kind = Motion::Kind::turn_in_place;
  m.start = start;
  m.direction = counter_clockwise ? 1.0 : -1.0;
  return m;
}

double progress_per_s(double v_left_mm_s, double v_right_mm_s, double wheel_base_mm) {
  const double sum = v_right_mm_s + v_left_mm_s;
  if (sum != 0) return 0.5 * std::abs(sum);
  return std::abs(v_right_mm_s - v_left_mm_s) / wheel_base_mm;
}

double heading_change_rad(const Motion& m, double progress) {
  switch (m.kind) {
    case Motion::Kind::arc:
      return m.curvature_per_mm * m.direction * progress;
    case Motion::Kind::turn_in_place:
      return m.direction * progress;
    default:
      return 0.0;
  }
}

double travel_mm(const Motion& m, double progress) {
  return (m.kind == Motion::Kind::straight || m.kind == Motion::Kind::arc) ? progress : 0.0;
}

Pose pose_after(const Motion& m, double progress) {
  Pose p = m.start;
  switch (m.kind) {
    case Motion::Kind::stationary:
      return p;
    case Motion::Kind::turn_in_place:
      p.theta_rad += m.direction * progress;
      return p;
    case Motion::Kind::straight:
    case Motion::Kind::arc: {
      // Chord of length |s|·sinc(dθ/2) along the mean heading θ + dθ/2.
      const double s = m.direction * progress;
      const double dtheta = m.curvature_per_mm * s;
      const double half = 0.5 * dtheta;
      const double sinc = std::abs(half) < 1e-8 ? 1.0 - half * half / 6.0 : std::sin(half) / half;
      const double mean = m.start.theta_rad + half;
      p.x_mm += s * sinc * std::cos(mean);
      p.y_mm += s * sinc * std::sin(mean);
      p.theta_rad += dtheta;
      return p;
    }
  }
  return p;
}

Vec2 rotation_center(const Motion& m) {
  if (m.kind != Motion::Kind::arc) return m.start.position();
  const double r = 1.0 / m.curvature_per_mm;
  return m.start.position() + Vec2{-std::sin(m.start.theta_rad), std::cos(m.start.theta_rad)} * r;
}

const char* to_string(Motion::Kind kind) {
  switch (kind) {
    case Motion::Kind::stationary:
      return "stationary";
    case Motion::Kind::straight:
      return "straight";
    case Motion::Kind::arc:
      return "arc";
    case Motion::Kind::turn_in_place:
      return "turn_in_place";
  }
  return "?";
}

}  // namespace nav::collision
