#pragma once
// The motion of a differential-drive robot under constant wheel speeds: a straight line, an arc
// of the fulcrum about a fixed centre, or a turn in place. The collision check measures how far
// along it the robot is free, in "progress" units: millimetres of fulcrum travel for straight
// lines and arcs, radians of heading change for turns in place.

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
Motion motion_from_wheel_speeds(const geometry::Pose& start, double v_left_mm_s,
                                double v_right_mm_s, double wheel_base_mm);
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
/// sine-cosine pair of half the heading change (a polynomial for |half| <= pi/4) instead of
/// three libm calls. Agrees with pose_after to within rounding (tests: 1e-9 mm, 1e-12 rad).
geometry::Pose pose_after(const Motion& motion, double progress, geometry::Vec2 start_heading);
/// sin and cos of x: fdlibm's kernel polynomials (within 1 ulp) for |x| <= pi/4, libm beyond.
void sin_cos(double x, double& sin_x, double& cos_x);
/// Centre of rotation of an arc or a turn in place (the fulcrum); meaningless for straight lines.
geometry::Vec2 rotation_center(const Motion& motion);

const char* to_string(Motion::Kind kind);

}  // namespace nav::collision
