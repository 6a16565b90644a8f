#include "nav/run/sensor_feed.hpp"

#include <algorithm>

namespace nav::run {

SimSensorFeed::SimSensorFeed(const sensing::SimSensorsConfig& config, const sim::GroundTruth& truth,
                             std::uint64_t seed)
    : truth_(truth) {
  // Separate streams: switching one sensor on leaves the other's noise as it was.
  if (config.localisation_enabled) localisation_.emplace(config.localisation, seed * 2 + 11);
  if (config.detector_enabled) detector_.emplace(config.detector, seed * 2 + 12);
}

void SimSensorFeed::set_true_robots(std::span<const sensing::SimRobot> robots) noexcept {
  robot_count_ = std::min(robots.size(), robots_.size());
  std::copy_n(robots.begin(), robot_count_, robots_.begin());
}

std::size_t SimSensorFeed::take(double t_s, double mono_s,
                                std::span<sensing::Message> out) noexcept {
  (void)mono_s;  // the simulated sensors sample and stamp in run time
  std::size_t n = 0;
  if (localisation_ && n < out.size()) {
    sensing::PoseMessage p;
    if (localisation_->step(t_s, truth_.true_pose(), p)) {
      out[n].kind = sensing::MessageKind::pose;
      out[n].pose = p;
      ++n;
    }
  }
  if (detector_ && n < out.size()) {
    sensing::RobotsMessage r;
    if (detector_->step(t_s, std::span(robots_.data(), robot_count_), r)) {
      out[n].kind = sensing::MessageKind::robots;
      out[n].robots = r;
      ++n;
    }
  }
  return n;
}

const sensing::SimSensorStats* SimSensorFeed::localisation_stats() const noexcept {
  return localisation_ ? &localisation_->stats() : nullptr;
}
const sensing::SimSensorStats* SimSensorFeed::detector_stats() const noexcept {
  return detector_ ? &detector_->stats() : nullptr;
}

std::size_t LiveSensorFeed::take(double t_s, double mono_s,
                                 std::span<sensing::Message> out) noexcept {
  std::size_t n = 0;
  if (udp_ != nullptr) n += udp_->drain(out.first(std::min(out.size(), max_datagrams_)), mono_s);
  if (tap_ != nullptr) n += tap_->take(out.subspan(n));
  const double to_run_s = t_s - mono_s;
  for (std::size_t i = 0; i < n; ++i) {
    if (out[i].kind == sensing::MessageKind::pose) out[i].pose.t_s += to_run_s;
    if (out[i].kind == sensing::MessageKind::robots) out[i].robots.t_s += to_run_s;
  }
  return n;
}

}  // namespace nav::run
