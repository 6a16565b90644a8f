#include "nav/collision/motion.hpp"

#include <cmath>

namespace nav::collision {

using geometry::Pose;
using geometry::Vec2;

Motion motion_from_wheel_speeds(const Pose& start, double v_left_mm_s, double v_right_mm_s,
                                double wheel_base_mm) {
  Motion m;
  m.start = start;
  const double sum = v_right_mm_s + v_left_mm_s;
  const double diff = v_right_mm_s - v_left_mm_s;
  if (sum == 0 && diff == 0) return m;
  if (sum == 0) {
    m.kind = Motion::Kind::turn_in_place;
    m.direction = diff > 0 ? 1.0 : -1.0;
    return m;
  }
  m.direction = sum > 0 ? 1.0 : -1.0;
  if (diff == 0) {
    m.kind = Motion::Kind::straight;
    return m;
  }
  m.kind = Motion::Kind::arc;
  // 1/R = (v_r - v_l) / ((W/2)(v_r + v_l)), without forming R (which overflows as diff -> 0).
  m.curvature_per_mm = diff / (0.5 * wheel_base_mm * sum);
  return m;
}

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

void sin_cos(double x, double& sin_x, double& cos_x) {
  if (!(std::abs(x) <= 0.7853981633974483)) {  // beyond pi/4, or NaN
    sin_x = std::sin(x);
    cos_x = std::cos(x);
    return;
  }
  // fdlibm k_sin.c / k_cos.c minimax coefficients on [-pi/4, pi/4].
  const double z = x * x;
  const double ps =
      z * (8.33333333332248946124e-03 +
           z * (-1.98412698298579493134e-04 +
                z * (2.75573137070700676789e-06 +
                     z * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10))));
  sin_x = x + x * z * (-1.66666666666666324348e-01 + ps);
  const double pc =
      z * (4.16666666666666019037e-02 +
           z * (-1.38888888888741095749e-03 +
                z * (2.48015872894767294178e-05 +
                     z * (-2.75573143513906633035e-07 +
                          z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11)))));
  // 1 - z/2 + z^2 pc, with fdlibm's split so that 1 - z/2 loses nothing to rounding.
  const double hz = 0.5 * z, w = 1.0 - hz;
  cos_x = w + (((1.0 - w) - hz) + z * pc);
}

Pose pose_after(const Motion& m, double progress, Vec2 start_heading) {
  Pose p = m.start;
  switch (m.kind) {
    case Motion::Kind::stationary:
      return p;
    case Motion::Kind::turn_in_place:
      p.theta_rad += m.direction * progress;
      return p;
    case Motion::Kind::straight:
    case Motion::Kind::arc: {
      const double s = m.direction * progress;
      const double dtheta = m.curvature_per_mm * s;
      const double half = 0.5 * dtheta;
      double sh = 0.0, ch = 1.0;
      sin_cos(half, sh, ch);
      const double sinc = std::abs(half) < 1e-8 ? 1.0 - half * half / 6.0 : sh / half;
      // The mean heading theta + dtheta/2 as the start heading turned by half.
      const double cm = start_heading.x * ch - start_heading.y * sh;
      const double sm = start_heading.y * ch + start_heading.x * sh;
      p.x_mm += s * sinc * cm;
      p.y_mm += s * sinc * sm;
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
