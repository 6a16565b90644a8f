#pragma once
// The motion of a differential-drive robot under constant wheel speeds: a straight line, an arc
// of the fulcrum about a fixed centre, or a turn in place. The collision check measures how far
// along it the robot is free, in "progress" units: millimetres of fulcrum travel for straight
// lines and arcs, radians of heading change for turns in place.

#include <cmath>
#include <cstdint>

#include "nav/geometry/vec2.hpp"

namespace nav::collision {

struct Motion {
  enum class Kind : std::uint8_t {
    stationary = 0,     ///< both wheel speeds zero: nothing moves
    straight = 1,       ///< v_l == v_r: the fulcrum moves along the heading (or against it)
    arc = 2,            ///< the fulcrum moves on a circle of radius 1 / |curvature_per_mm|
    turn_in_place = 3,  ///< v_l == -v_r: the robot rotates about its fulcrum
  };
  Kind kind = Kind::stationary;
  geometry::Pose start;
  /// straight, arc: +1 forward, -1 backward (the sign of the fulcrum speed (v_l + v_r) / 2).
  /// turn_in_place: +1 counter-clockwise, -1 clockwise. stationary: +1.
  double direction = 1.0;
  /// arc: 1 / R with R = (W/2)(v_r + v_l)/(v_r - v_l); R > 0 puts the centre on the robot's left,
  /// whatever the direction. The heading changes by curvature * direction * travel. 0 otherwise.
  double curvature_per_mm = 0.0;
};

/// The motion that constant wheel speeds produce (mm/s, any signs; wheel_base_mm > 0).
/// v_l == v_r exactly is straight, v_l == -v_r exactly turns in place, both 0 is stationary.
/// (Inline, like the fast pose_after below: the controller calls both once per sample.)
inline Motion motion_from_wheel_speeds(const geometry::Pose& start, double v_left_mm_s,
                                       double v_right_mm_s, double wheel_base_mm) {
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

/// Straight ahead (backward = false) or straight back.
Motion straight_motion(const geometry::Pose& start, bool backward = false);
/// Along a circle of signed curvature (> 0: centre on the left); curvature 0 is straight.
Motion arc_motion(const geometry::Pose& start, double curvature_per_mm, bool backward = false);
/// Rotation about the fulcrum.
Motion turn_in_place_motion(const geometry::Pose& start, bool counter_clockwise);

/// Progress per second at these wheel speeds: |v_l + v_r| / 2 in mm/s for straight lines and
/// arcs, |v_r - v_l| / W in rad/s for turns in place, 0 when stationary.
double progress_per_s(double v_left_mm_s, double v_right_mm_s, double wheel_base_mm);

/// Signed heading change after `progress` (mm, or rad when turning in place).
double heading_change_rad(const Motion& motion, double progress);
/// Fulcrum travel (mm, >= 0) after `progress`; 0 when turning in place or stationary.
double travel_mm(const Motion& motion, double progress);
/// The pose after `progress`, in closed form (stable for tiny curvatures: no far-away centre).
geometry::Pose pose_after(const Motion& motion, double progress);
/// The same closed form for the many poses of one start (a control cycle's samples, a query's
/// chord points): `start_heading` is (cos, sin) of motion.start.theta_rad, and each call costs one
/// sine-cosine pair of half the heading change (sin_cos, polynomials) instead of three libm
/// calls. Agrees with pose_after to within rounding (tests: 1e-9 mm; the heading is
/// the same sum).
inline geometry::Pose pose_after(const Motion& motion, double progress,
                                 geometry::Vec2 start_heading);
/// sin and cos of x, within two ulp: fdlibm's kernel polynomials on [-pi/4, pi/4] after a
/// Cody-Waite reduction by multiples of pi/2 (|x| <= 1e5), libm beyond.
inline void sin_cos(double x, double& sin_x, double& cos_x) {
  if (!(std::abs(x) <= 1e5)) {  // far (the two-part pi/2 would lose bits), or NaN
    sin_x = std::sin(x);
    cos_x = std::cos(x);
    return;
  }
  // r = x - n pi/2 with pi/2 split in 33 + 53 bits: n * (first part) is exact for |n| < 2^20.
  const double n = std::nearbyint(x * 0.63661977236758134308);
  const double r = (x - n * 1.57079632673412561417e+00) - n * 6.07710050650619224932e-11;
  // fdlibm k_sin.c / k_cos.c minimax coefficients on [-pi/4, pi/4].
  const double z = r * r;
  const double ps =
      z * (8.33333333332248946124e-03 +
           z * (-1.98412698298579493134e-04 +
                z * (2.75573137070700676789e-06 +
                     z * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10))));
  const double s = r + r * z * (-1.66666666666666324348e-01 + ps);
  const double pc =
      z * (4.16666666666666019037e-02 +
           z * (-1.38888888888741095749e-03 +
                z * (2.48015872894767294178e-05 +
                     z * (-2.75573143513906633035e-07 +
                          z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11)))));
  // 1 - z/2 + z^2 pc, with fdlibm's split so that 1 - z/2 loses nothing to rounding.
  const double hz = 0.5 * z, w = 1.0 - hz;
  const double c = w + (((1.0 - w) - hz) + z * pc);
  switch (static_cast<long long>(n) & 3) {
    case 0:
      sin_x = s, cos_x = c;
      break;
    case 1:
      sin_x = c, cos_x = -s;
      break;
    case 2:
      sin_x = -s, cos_x = -c;
      break;
    default:
      sin_x = -c, cos_x = s;
      break;
  }
}

/// Centre of rotation of an arc or a turn in place (the fulcrum); meaningless for straight lines.
geometry::Vec2 rotation_center(const Motion& motion);

const char* to_string(Motion::Kind kind);

inline geometry::Pose pose_after(const Motion& m, double progress, geometry::Vec2 start_heading) {
  geometry::Pose p = m.start;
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

}  // namespace nav::collision
