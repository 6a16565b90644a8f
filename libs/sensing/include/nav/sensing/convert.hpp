#pragma once
// From sensor messages to the filters' inputs (nav::estimate), for the loop.

#include <cstddef>
#include <span>

#include "nav/estimate/pose_filter.hpp"
#include "nav/estimate/tracker.hpp"
#include "nav/sensing/messages.hpp"

namespace nav::sensing {

inline estimate::PoseMeasurement to_measurement(const PoseMessage& p) {
  estimate::PoseMeasurement m;
  m.t_s = p.t_s;
  m.x_mm = p.x_mm;
  m.y_mm = p.y_mm;
  m.has_theta = p.has_theta;
  m.theta_rad = p.theta_rad;
  m.sigma_xy_mm = p.sigma_xy_mm;
  m.sigma_theta_rad = p.sigma_theta_rad;
  return m;
}

/// Fills `out` (at least kMaxRobots) with the message's robots; returns how many.
inline std::size_t to_detections(const RobotsMessage& r, std::span<estimate::Detection> out) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < r.count && i < kMaxRobots && n < out.size(); ++i, ++n) {
    const RobotReport& s = r.robots[i];
    estimate::Detection& d = out[n];
    d.id = s.id;
    d.x_mm = s.x_mm;
    d.y_mm = s.y_mm;
    d.radius_mm = s.radius_mm;
    d.has_velocity = s.has_velocity;
    d.vx_mm_s = s.vx_mm_s;
    d.vy_mm_s = s.vy_mm_s;
  }
  return n;
}

}  // namespace nav::sensing
