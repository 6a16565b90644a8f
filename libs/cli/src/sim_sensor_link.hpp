#pragma once
// nav-sim's sensors (docs/sensing.md): the simulated localisation and detector of a parameters
// file's `sim:` block look at the model's true pose and at the scripted opponents (played
// against the robot's true pose), and what they report goes to nav-run the way a real sensor's
// would: JSON datagrams to the UDP endpoint of a tablenav-sensors/1 file, or CAN frames with its
// byte layout on nav-sim's bus. Stamps are monotonic seconds (nav-run's clock on this machine).

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "nav/can/bus.hpp"
#include "nav/run/mission.hpp"
#include "nav/sensing/can_codec.hpp"
#include "nav/sensing/sensors_config.hpp"
#include "nav/sensing/sim_sensors.hpp"
#include "nav/sensing/udp.hpp"

namespace nav::cli {

class SimSensorLink {
 public:
  /// Throws nav::Error when the UDP socket cannot be made, or when the sensors file gives the
  /// reports no way to nav-run (neither udp nor CAN frames for what is simulated).
  SimSensorLink(const sensing::SimSensorsConfig& sim, const sensing::SensorsConfig& sensors,
                std::vector<run::OpponentScript> opponents, std::uint64_t seed);

  /// One step at t_s since the start (mono_s: now on the monotonic clock): the opponents move,
  /// the sensors sample, what is due is sent. No allocation.
  void step(double t_s, double mono_s, const geometry::Pose& robot_truth, can::Bus& bus) noexcept;

  /// The opponents' true places after the latest step.
  std::span<const sensing::SimRobot> opponents() const noexcept {
    return {robots_.data(), opponent_count_};
  }
  /// One line: samples, deliveries, send failures.
  std::string summary() const;

 private:
  void send(const sensing::Message& m, double mono_s, can::Bus& bus) noexcept;

  sensing::SensorsConfig sensors_;
  std::vector<run::OpponentScript> scripts_;
  std::vector<run::OpponentPlayer> players_;
  std::array<sensing::SimRobot, sensing::kMaxRobots> robots_{};
  std::size_t opponent_count_ = 0;
  std::array<geometry::Vec2, sensing::kMaxRobots> last_{};
  double last_t_s_ = -1.0;
  std::optional<sensing::SimLocalisation> localisation_;
  std::optional<sensing::SimDetector> detector_;
  std::unique_ptr<sensing::UdpSender> udp_;
  sensing::CanSensorCodec codec_;
  std::uint64_t sent_ = 0, send_failures_ = 0;
};

}  // namespace nav::cli
