#include "sim_sensor_link.hpp"

#include <cmath>
#include <cstdio>

#include "nav/core/error.hpp"

namespace nav::cli {

SimSensorLink::SimSensorLink(const sensing::SimSensorsConfig& sim,
                             const sensing::SensorsConfig& sensors,
                             std::vector<run::OpponentScript> opponents, std::uint64_t seed)
    : sensors_(sensors), scripts_(std::move(opponents)), codec_(sensors_) {
  if (scripts_.size() > sensing::kMaxRobots) {
    throw Error("at most " + std::to_string(sensing::kMaxRobots) + " --opponent files");
  }
  players_.reserve(scripts_.size());
  for (const run::OpponentScript& s : scripts_) players_.emplace_back(s);
  opponent_count_ = scripts_.size();
  const bool can_pose = sensors_.can_pose.present;
  const bool can_robots = sensors_.can_robot_count > 0;
  if (sim.localisation_enabled && !sensors_.udp.enabled && !can_pose) {
    throw Error(
        "sim.localisation is on but the sensors file has neither udp nor can.pose: "
        "nav-run would never hear it");
  }
  if (sim.detector_enabled && !sensors_.udp.enabled && !can_robots) {
    throw Error("sim.detector is on but the sensors file has neither udp nor can.robots");
  }
  // The same streams as nav-run --bus sim's simulated sensors (run::SimSensorFeed).
  if (sim.localisation_enabled) localisation_.emplace(sim.localisation, seed * 2 + 11);
  if (sim.detector_enabled) detector_.emplace(sim.detector, seed * 2 + 12);
  if (sensors_.udp.enabled) {
    udp_ = std::make_unique<sensing::UdpSender>(sensors_.udp.port, sensors_.udp.host);
  }
}

void SimSensorLink::step(double t, double mono_s, const geometry::Pose& robot_truth,
                         can::Bus& bus) noexcept {
  const double dt = last_t_s_ < 0.0 ? 0.0 : t - last_t_s_;
  last_t_s_ = t;
  for (std::size_t i = 0; i < opponent_count_; ++i) {
    const geometry::Vec2 at = players_[i].step(t, robot_truth.position()).position;
    const geometry::Vec2 v = dt > 0.0 ? (at - last_[i]) / dt : geometry::Vec2{0.0, 0.0};
    last_[i] = at;
    robots_[i] = {static_cast<int>(i) + 1, at.x, at.y, scripts_[i].radius_mm, v.x, v.y};
  }
  // The sensors sample in run time; the messages carry monotonic stamps.
  const double to_mono_s = mono_s - t;
  sensing::Message m;
  if (localisation_) {
    m.kind = sensing::MessageKind::pose;
    if (localisation_->step(t, robot_truth, m.pose)) {
      m.pose.t_s += to_mono_s;
      send(m, mono_s, bus);
    }
  }
  if (detector_) {
    m.kind = sensing::MessageKind::robots;
    if (detector_->step(t, opponents(), m.robots)) {
      m.robots.t_s += to_mono_s;
      send(m, mono_s, bus);
    }
  }
}

void SimSensorLink::send(const sensing::Message& m, double mono_s, can::Bus& bus) noexcept {
  if (udp_) {
    ++sent_;
    if (!udp_->send(m)) ++send_failures_;
    return;
  }
  can::CanFrame f;
  if (m.kind == sensing::MessageKind::pose) {
    if (!codec_.encode_pose(m.pose, mono_s, f)) return;
    ++sent_;
    if (bus.try_send(f) != can::SendStatus::ok) ++send_failures_;
    return;
  }
  // One frame per robot seen, in the slots of the sensors file's can.robots.
  for (std::size_t i = 0; i < m.robots.count && i < sensors_.can_robot_count; ++i) {
    if (!codec_.encode_robot(i, m.robots.robots[i], m.robots.t_s, mono_s, f)) continue;
    ++sent_;
    if (bus.try_send(f) != can::SendStatus::ok) ++send_failures_;
  }
}

std::string SimSensorLink::summary() const {
  char line[300];
  const sensing::SimSensorStats none;
  const sensing::SimSensorStats& l = localisation_ ? localisation_->stats() : none;
  const sensing::SimSensorStats& d = detector_ ? detector_->stats() : none;
  std::snprintf(
      line, sizeof line,
      "sensors: localisation %llu samples (%llu dropped, %llu outliers), detector "
      "%llu reports (%llu robots missed); %llu messages sent over %s, %llu failed",
      static_cast<unsigned long long>(l.samples), static_cast<unsigned long long>(l.dropped),
      static_cast<unsigned long long>(l.outliers), static_cast<unsigned long long>(d.samples),
      static_cast<unsigned long long>(d.missed), static_cast<unsigned long long>(sent_),
      udp_ ? "udp" : "can", static_cast<unsigned long long>(send_failures_));
  return line;
}

}  // namespace nav::cli
