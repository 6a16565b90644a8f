#pragma once
// The dynamic window in wheel-speed space (Maróti et al., Section IV): the square of (v_l, v_r)
// reachable within one control period under the per-wheel acceleration limit, clipped to the
// speed limits; and the braking model that decides admissibility.

#include <algorithm>
#include <cmath>

namespace nav::dwa {

struct WheelSpeeds {
  double left_mm_s = 0.0;
  double right_mm_s = 0.0;
  constexpr bool operator==(const WheelSpeeds&) const = default;
};

struct WheelLimits {
  double max_speed_mm_s = 0.0;   ///< |v| of each wheel
  double max_accel_mm_s2 = 0.0;  ///< |dv/dt| of each wheel, accelerating and braking
};

struct DynamicWindow {
  double left_min_mm_s = 0.0, left_max_mm_s = 0.0;
  double right_min_mm_s = 0.0, right_max_mm_s = 0.0;
  /// Only (v_l + v_r) / 2 >= 0 may be chosen (pushing, or a robot that must not back up).
  bool no_reverse = false;

  double left_span_mm_s() const { return left_max_mm_s - left_min_mm_s; }
  double right_span_mm_s() const { return right_max_mm_s - right_min_mm_s; }
  bool contains(WheelSpeeds v) const {
    return v.left_mm_s >= left_min_mm_s && v.left_mm_s <= left_max_mm_s &&
           v.right_mm_s >= right_min_mm_s && v.right_mm_s <= right_max_mm_s &&
           (!no_reverse || v.left_mm_s + v.right_mm_s >= 0.0);
  }
};

/// The window around the current wheel speeds: each wheel may change by max_accel * cycle_s,
/// clipped to +-max_speed. A current speed beyond the limit (measurement noise) still yields a
/// non-empty window: the clip keeps at least the reachable point nearest the limit.
inline DynamicWindow dynamic_window(WheelSpeeds current, const WheelLimits& limits, double cycle_s,
                                    bool no_reverse = false) {
  const double dv = limits.max_accel_mm_s2 * cycle_s;
  const double vmax = limits.max_speed_mm_s;
  const auto clip = [&](double v, double& lo, double& hi) {
    lo = std::clamp(v - dv, -vmax, vmax);
    hi = std::clamp(v + dv, -vmax, vmax);
  };
  DynamicWindow w;
  clip(current.left_mm_s, w.left_min_mm_s, w.left_max_mm_s);
  clip(current.right_mm_s, w.right_min_mm_s, w.right_max_mm_s);
  w.no_reverse = no_reverse;
  return w;
}

/// Fulcrum speed (mm/s, signed) and turn rate (rad/s, counter-clockwise positive).
inline double linear_speed_mm_s(WheelSpeeds v) { return 0.5 * (v.left_mm_s + v.right_mm_s); }
inline double turn_rate_rad_s(WheelSpeeds v, double wheel_base_mm) {
  return (v.right_mm_s - v.left_mm_s) / wheel_base_mm;
}

/// Time to stop when both wheels brake in proportion (the curvature is kept) and the faster
/// wheel brakes at the limit.
inline double stop_time_s(WheelSpeeds v, double max_accel_mm_s2) {
  return std::max(std::abs(v.left_mm_s), std::abs(v.right_mm_s)) / max_accel_mm_s2;
}

/// Progress the arc of `v` needs to be admissible, in the collision check's units (mm of fulcrum
/// travel, rad when turning in place): one cycle at v, then braking along the same curvature,
/// v * T + v * t_stop / 2. `progress_rate` is collision::progress_per_s of v.
inline double required_progress(WheelSpeeds v, double progress_rate, double cycle_s,
                                double max_accel_mm_s2) {
  return progress_rate * (cycle_s + 0.5 * stop_time_s(v, max_accel_mm_s2));
}

/// Braking at the limit along the current arc: both wheels scaled down so the faster one loses
/// max_accel * cycle_s (the safe fallback when nothing is admissible).
inline WheelSpeeds braking_command(WheelSpeeds current, double max_accel_mm_s2, double cycle_s) {
  const double fastest = std::max(std::abs(current.left_mm_s), std::abs(current.right_mm_s));
  if (fastest <= 0.0) return {0.0, 0.0};
  const double next = std::max(0.0, fastest - max_accel_mm_s2 * cycle_s);
  const double k = next / fastest;
  return {current.left_mm_s * k, current.right_mm_s * k};
}

}  // namespace nav::dwa
