#pragma once
// nav-sim's sensors (docs/sensing.md): the simulated localisation and detector of a parameters
// file's `sim:` block (run::SimSensorFeed, as --bus sim plays them) look at the model's true pose
// and at the scripted opponents (run::ScriptedOpponent, played against the robot's true pose),
// and what they report goes to nav-run the way a real sensor's would: JSON datagrams to the UDP
// endpoint of a tablenav-sensors/1 file, or CAN frames with its byte layout on nav-sim's bus.
// Stamps are monotonic seconds (nav-run's clock on this machine).

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "nav/can/bus.hpp"
#include "nav/run/opponents.hpp"
#include "nav/run/sensor_feed.hpp"
#include "nav/sensing/can_codec.hpp"
#include "nav/sensing/sensors_config.hpp"
#include "nav/sensing/udp.hpp"
#include "nav/sim/truth.hpp"

namespace nav::cli {

class SimSensorLink {
 public:
  /// `truth` must outlive the link. Throws nav::Error when the UDP socket cannot be made, or
  /// when the sensors file gives the reports no way to nav-run (neither udp nor CAN frames for
  /// what is simulated).
  SimSensorLink(const sensing::SimSensorsConfig& sim, const sensing::SensorsConfig& sensors,
                std::vector<run::OpponentScript> opponents, const sim::GroundTruth& truth,
                std::uint64_t seed);

  /// One step at t_s since the start (mono_s: now on the monotonic clock): the opponents move,
  /// the sensors sample, what is due is sent. No allocation.
  void step(double t_s, double mono_s, can::Bus& bus) noexcept;

  /// The opponents' true places after the latest step.
  std::span<const sensing::SimRobot> opponents() const noexcept {
    return {robots_.data(), players_.size()};
  }
  /// One line: samples, deliveries, send failures.
  std::string summary() const;

 private:
  void send(const sensing::Message& m, double mono_s, can::Bus& bus) noexcept;

  sensing::SensorsConfig sensors_;
  const sim::GroundTruth& truth_;
  std::vector<run::OpponentScript> scripts_;
  std::vector<run::ScriptedOpponent> players_;
  std::array<sensing::SimRobot, sensing::kMaxRobots> robots_{};
  run::SimSensorFeed feed_;
  std::array<sensing::Message, 2> inbox_{};
  std::unique_ptr<sensing::UdpSender> udp_;
  sensing::CanSensorCodec codec_;
  std::uint64_t sent_ = 0, send_failures_ = 0;
};

}  // namespace nav::cli
