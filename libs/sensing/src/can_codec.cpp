#include "nav/sensing/can_codec.hpp"

#include <cmath>

#include "nav/can/mapped.hpp"

namespace nav::sensing {

const char* to_string(CanDecodeError error) {
  switch (error) {
    case CanDecodeError::none:
      return "none";
    case CanDecodeError::remote_request:
      return "remote request frame";
    case CanDecodeError::too_short:
      return "frame too short";
    case CanDecodeError::non_finite:
      return "non-finite value";
    case CanDecodeError::bad_sigma:
      return "sigma not positive";
    case CanDecodeError::bad_radius:
      return "radius not positive";
    case CanDecodeError::bad_age:
      return "negative age";
    case CanDecodeError::bad_id:
      return "robot id out of range";
  }
  return "?";
}

namespace {

bool same_id(const can::CanFrame& f, std::uint32_t id, bool extended) {
  return f.id == id && f.extended == extended;
}

double frame_time_s(const can::CanFrame& f) { return can::seconds(f.time.time_since_epoch()); }

/// A blank data frame of the source's id and length.
can::CanFrame blank(std::uint32_t id, bool extended, int dlc, double now_s) {
  can::CanFrame f;
  f.id = id;
  f.extended = extended;
  f.dlc = static_cast<std::uint8_t>(dlc);
  f.time = can::MonoTime(can::from_seconds(now_s));
  return f;
}

}  // namespace

CanSensorCodec::CanSensorCodec(const SensorsConfig& config) noexcept
    : pose_(config.can_pose), robots_(config.can_robots), robot_count_(config.can_robot_count) {}

bool CanSensorCodec::is_sensor_frame(const can::CanFrame& f) const noexcept {
  if (pose_.present && same_id(f, pose_.id, pose_.extended)) return true;
  for (std::size_t i = 0; i < robot_count_; ++i) {
    if (same_id(f, robots_[i].id, robots_[i].extended)) return true;
  }
  return false;
}

CanDecodeStatus CanSensorCodec::fail(CanDecodeError e) noexcept {
  if (stats_.malformed == 0) stats_.first_error = e;
  stats_.last_error = e;
  ++stats_.malformed;
  return CanDecodeStatus::malformed;
}

CanDecodeStatus CanSensorCodec::decode(const can::CanFrame& f, Message& out) noexcept {
  const bool is_pose = pose_.present && same_id(f, pose_.id, pose_.extended);
  std::size_t slot = robot_count_;
  if (!is_pose) {
    for (std::size_t i = 0; i < robot_count_; ++i) {
      if (same_id(f, robots_[i].id, robots_[i].extended)) {
        slot = i;
        break;
      }
    }
    if (slot == robot_count_) return CanDecodeStatus::not_ours;
  }
  if (f.rtr) return fail(CanDecodeError::remote_request);
  const int dlc = is_pose ? pose_.dlc : robots_[slot].dlc;
  if (f.dlc < dlc || f.dlc > can::kMaxDlc) return fail(CanDecodeError::too_short);
  // decode() fails only on a short frame (checked) or a non-finite float32.
  const auto get = [&](const can::SignalSpec& s, double& v) {
    return can::mapped::decode(f, s, v);
  };
  if (is_pose) {
    PoseMessage p;
    double age = pose_.latency_s;
    if (!get(pose_.x, p.x_mm) || !get(pose_.y, p.y_mm)) return fail(CanDecodeError::non_finite);
    p.sigma_xy_mm = pose_.sigma_xy_mm;
    if (pose_.sigma_xy.present && !get(pose_.sigma_xy, p.sigma_xy_mm)) {
      return fail(CanDecodeError::non_finite);
    }
    if (!(p.sigma_xy_mm > 0.0)) return fail(CanDecodeError::bad_sigma);
    if (pose_.theta.present) {
      p.has_theta = true;
      if (!get(pose_.theta, p.theta_rad)) return fail(CanDecodeError::non_finite);
      p.sigma_theta_rad = pose_.sigma_theta_rad;
      if (pose_.sigma_theta.present && !get(pose_.sigma_theta, p.sigma_theta_rad)) {
        return fail(CanDecodeError::non_finite);
      }
      if (!(p.sigma_theta_rad > 0.0)) return fail(CanDecodeError::bad_sigma);
    }
    if (pose_.age.present && !get(pose_.age, age)) return fail(CanDecodeError::non_finite);
    if (!(age >= 0.0)) return fail(CanDecodeError::bad_age);
    p.t_s = frame_time_s(f) - age;
    out.kind = MessageKind::pose;
    out.pose = p;
    ++stats_.messages;
    return CanDecodeStatus::message;
  }
  const CanRobotSource& s = robots_[slot];
  if (s.valid.present) {
    double raw = 0.0;
    if (!can::mapped::extract(f, s.valid, raw)) return fail(CanDecodeError::too_short);
    if (raw == 0.0) {
      ++stats_.not_detected;
      return CanDecodeStatus::not_detected;
    }
  }
  RobotReport r;
  double age = s.latency_s;
  if (!get(s.x, r.x_mm) || !get(s.y, r.y_mm)) return fail(CanDecodeError::non_finite);
  r.radius_mm = s.radius_mm;
  if (s.radius.present && !get(s.radius, r.radius_mm)) return fail(CanDecodeError::non_finite);
  if (!(r.radius_mm > 0.0)) return fail(CanDecodeError::bad_radius);
  if (s.vx.present) {
    r.has_velocity = true;
    if (!get(s.vx, r.vx_mm_s) || !get(s.vy, r.vy_mm_s)) return fail(CanDecodeError::non_finite);
  }
  r.id = s.robot_id_constant;
  if (s.robot_id.present) {
    double id = 0.0;
    if (!get(s.robot_id, id)) return fail(CanDecodeError::non_finite);
    id = std::round(id);
    if (!(id >= 0.0 && id <= 1e6)) return fail(CanDecodeError::bad_id);
    r.id = static_cast<int>(id);
  }
  if (s.age.present && !get(s.age, age)) return fail(CanDecodeError::non_finite);
  if (!(age >= 0.0)) return fail(CanDecodeError::bad_age);
  out.kind = MessageKind::robots;
  out.robots = RobotsMessage{};
  out.robots.t_s = frame_time_s(f) - age;
  out.robots.count = 1;
  out.robots.robots[0] = r;
  ++stats_.messages;
  return CanDecodeStatus::message;
}

bool CanSensorCodec::encode_pose(const PoseMessage& p, double now_s,
                                 can::CanFrame& out) const noexcept {
  if (!pose_.present) return false;
  out = blank(pose_.id, pose_.extended, pose_.dlc, now_s);
  can::mapped::encode(out, pose_.x, p.x_mm);
  can::mapped::encode(out, pose_.y, p.y_mm);
  if (pose_.theta.present) can::mapped::encode(out, pose_.theta, p.theta_rad);
  if (pose_.sigma_xy.present) can::mapped::encode(out, pose_.sigma_xy, p.sigma_xy_mm);
  if (pose_.sigma_theta.present) can::mapped::encode(out, pose_.sigma_theta, p.sigma_theta_rad);
  if (pose_.age.present) can::mapped::encode(out, pose_.age, now_s - p.t_s);
  return true;
}

bool CanSensorCodec::encode_robot(std::size_t slot, const RobotReport& r, double t_s, double now_s,
                                  can::CanFrame& out) const noexcept {
  if (slot >= robot_count_) return false;
  const CanRobotSource& s = robots_[slot];
  out = blank(s.id, s.extended, s.dlc, now_s);
  can::mapped::encode(out, s.x, r.x_mm);
  can::mapped::encode(out, s.y, r.y_mm);
  if (s.radius.present) can::mapped::encode(out, s.radius, r.radius_mm);
  if (s.vx.present) {
    can::mapped::encode(out, s.vx, r.has_velocity ? r.vx_mm_s : 0.0);
    can::mapped::encode(out, s.vy, r.has_velocity ? r.vy_mm_s : 0.0);
  }
  if (s.robot_id.present) can::mapped::encode(out, s.robot_id, r.id >= 0 ? r.id : 0);
  if (s.valid.present) can::mapped::encode(out, s.valid, s.valid.scale);  // raw 1
  if (s.age.present) can::mapped::encode(out, s.age, now_s - t_s);
  return true;
}

}  // namespace nav::sensing
