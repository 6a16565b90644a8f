#include "sim_sensor_link.hpp"

#include <cstdio>

#include "nav/core/error.hpp"

namespace nav::cli {

SimSensorLink::SimSensorLink(const sensing::SimSensorsConfig& sim,
                             const sensing::SensorsConfig& sensors,
                             std::vector<run::OpponentScript> opponents,
                             const sim::GroundTruth& truth, std::uint64_t seed)
    : sensors_(sensors),
      truth_(truth),
      scripts_(std::move(opponents)),
      feed_(sim, truth, seed),
      codec_(sensors_) {
  if (scripts_.size() > sensing::kMaxRobots) {
    throw Error("at most " + std::to_string(sensing::kMaxRobots) + " --opponent files");
  }
  players_.reserve(scripts_.size());
  for (std::size_t i = 0; i < scripts_.size(); ++i) {
    players_.emplace_back(scripts_[i], static_cast<int>(i) + 1);
  }
  if (sim.localisation_enabled && !sensors_.udp.enabled && !sensors_.can_pose.present) {
    throw Error(
        "sim.localisation is on but the sensors file has neither udp nor can.pose: "
        "nav-run would never hear it");
  }
  if (sim.detector_enabled && !sensors_.udp.enabled && sensors_.can_robot_count == 0) {
    throw Error("sim.detector is on but the sensors file has neither udp nor can.robots");
  }
  if (sensors_.udp.enabled) {
    udp_ = std::make_unique<sensing::UdpSender>(sensors_.udp.port, sensors_.udp.host);
  }
}

void SimSensorLink::step(double t, double mono_s, can::Bus& bus) noexcept {
  for (std::size_t i = 0; i < players_.size(); ++i) {
    robots_[i] = players_[i].step(t, truth_.true_pose().position());
  }
  feed_.set_true_robots(opponents());
  // The sensors sample and stamp in run time; the messages carry monotonic stamps.
  const std::size_t n = feed_.take(t, mono_s, inbox_);
  for (std::size_t i = 0; i < n; ++i) {
    sensing::Message& m = inbox_[i];
    if (m.kind == sensing::MessageKind::pose) m.pose.t_s += mono_s - t;
    if (m.kind == sensing::MessageKind::robots) m.robots.t_s += mono_s - t;
    send(m, mono_s, bus);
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
  const sensing::SimSensorStats* l = feed_.localisation_stats();
  const sensing::SimSensorStats* d = feed_.detector_stats();
  if (l == nullptr) l = &none;
  if (d == nullptr) d = &none;
  std::snprintf(
      line, sizeof line,
      "sensors: localisation %llu samples (%llu dropped, %llu outliers), detector "
      "%llu reports (%llu robots missed); %llu messages sent over %s, %llu failed",
      static_cast<unsigned long long>(l->samples), static_cast<unsigned long long>(l->dropped),
      static_cast<unsigned long long>(l->outliers), static_cast<unsigned long long>(d->samples),
      static_cast<unsigned long long>(d->missed), static_cast<unsigned long long>(sent_),
      udp_ ? "udp" : "can", static_cast<unsigned long long>(send_failures_));
  return line;
}

}  // namespace nav::cli
