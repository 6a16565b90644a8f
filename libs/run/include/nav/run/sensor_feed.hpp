#pragma once
// Where the run loop's sensor messages come from (docs/sensing.md): the live sources a
// --sensors file names (the UDP endpoint, the sensor frames taken off the drives' bus), or the
// simulated localisation and detector looking at the simulation's truth. The loop hands the
// messages to the pose filter and the tracker, which run on run time (seconds since the run's
// first cycle): a feed returns its messages stamped in run time.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "nav/sensing/messages.hpp"
#include "nav/sensing/sensor_tap_bus.hpp"
#include "nav/sensing/sim_sensors.hpp"
#include "nav/sensing/udp.hpp"
#include "nav/sim/truth.hpp"

namespace nav::run {

class SensorFeed {
 public:
  virtual ~SensorFeed() = default;
  /// Moves the messages that arrived into `out` (at most out.size(); the rest wait) and returns
  /// how many. t_s: run time now; mono_s: the same instant on the monotonic clock (what the live
  /// sources stamp with). No allocation, no exceptions.
  virtual std::size_t take(double t_s, double mono_s, std::span<sensing::Message> out) noexcept = 0;
  /// Simulation: the other robots as they truly are at the next take() (what a simulated
  /// detector looks at). Live feeds ignore it.
  virtual void set_true_robots(std::span<const sensing::SimRobot> robots) noexcept { (void)robots; }
};

/// The simulated sensors of the parameters file's `sim:` block (localisation, detector; either
/// may be off), looking at `truth` and at the robots set_true_robots gives. Seeded.
class SimSensorFeed final : public SensorFeed {
 public:
  SimSensorFeed(const sensing::SimSensorsConfig& config, const sim::GroundTruth& truth,
                std::uint64_t seed);
  std::size_t take(double t_s, double mono_s, std::span<sensing::Message> out) noexcept override;
  void set_true_robots(std::span<const sensing::SimRobot> robots) noexcept override;
  /// Null for a sensor that is off.
  const sensing::SimSensorStats* localisation_stats() const noexcept;
  const sensing::SimSensorStats* detector_stats() const noexcept;

 private:
  const sim::GroundTruth& truth_;
  std::optional<sensing::SimLocalisation> localisation_;
  std::optional<sensing::SimDetector> detector_;
  std::array<sensing::SimRobot, sensing::kMaxRobots> robots_{};
  std::size_t robot_count_ = 0;
};

/// The live sources of a --sensors file: the UDP endpoint and the sensor frames a SensorTapBus
/// took off the bus (either may be null). Their monotonic stamps are moved to run time.
class LiveSensorFeed final : public SensorFeed {
 public:
  /// Both must outlive the feed; at most max_datagrams UDP datagrams are read per take().
  LiveSensorFeed(sensing::UdpReceiver* udp, sensing::SensorTapBus* tap,
                 std::size_t max_datagrams) noexcept
      : udp_(udp), tap_(tap), max_datagrams_(max_datagrams) {}
  std::size_t take(double t_s, double mono_s, std::span<sensing::Message> out) noexcept override;

 private:
  sensing::UdpReceiver* udp_;
  sensing::SensorTapBus* tap_;
  std::size_t max_datagrams_;
};

}  // namespace nav::run
