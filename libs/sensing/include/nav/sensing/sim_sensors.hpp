#pragma once
// Simulated sensors for nav-sim, `--bus sim`, the soak and the scenarios (docs/sensing.md): a
// localisation source and an opponent detector that sample the true poses at their rate, add
// seeded noise, drop or corrupt some samples, and deliver each one latency_s later, stamped
// with the time it was taken: the same PoseMessage / RobotsMessage the live sources give.
// Fixed-size queues, no allocation after construction, no exceptions in step().
//
// Parameters file spelling (under `sim:`, read by read_sim_sensors):
//   sim:
//     localisation: {rate_hz: 10, sigma_mm: 5, sigma_deg: 0.5, latency_s: 0.05, dropout: 0.0,
//                    outliers: 0.0}
//     detector: {rate_hz: 10, sigma_mm: 15, latency_s: 0.08, miss_rate: 0.1}

#include <yaml-cpp/yaml.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <random>
#include <span>

#include "nav/geometry/vec2.hpp"
#include "nav/sensing/messages.hpp"
#include "nav/yamlio/reader.hpp"

namespace nav::sensing {

/// A time window [start_s, start_s + duration_s) on the simulation clock; duration 0: none.
struct SimWindow {
  double start_s = 0.0;
  double duration_s = 0.0;
  bool contains(double t) const {
    return duration_s > 0.0 && t >= start_s && t < start_s + duration_s;
  }
};

struct LocalisationSimParams {
  double rate_hz = 10.0;
  double sigma_mm = 5.0;      ///< noise of x and y (and the σ the messages report)
  double sigma_deg = 0.5;     ///< noise of θ
  double latency_s = 0.05;    ///< from the sample to its delivery
  double dropout = 0.0;       ///< probability that a sample is lost
  double outliers = 0.0;      ///< probability that a sample is off by outlier_mm
  double outlier_mm = 300.0;  ///< the outliers' distance from the truth (random direction)
  bool theta = true;          ///< the messages carry θ
  SimWindow outage;           ///< no samples at all in this window (a localisation outage)
  SimWindow outlier_burst;    ///< every sample an outlier in this window
};

struct DetectorSimParams {
  double rate_hz = 10.0;
  double sigma_mm = 15.0;  ///< noise of each robot's x and y
  double latency_s = 0.08;
  double miss_rate = 0.1;  ///< probability that a robot is missing from a report
  bool ids = true;         ///< reports carry the robots' ids
  bool velocity = false;   ///< reports carry velocities (with sigma_velocity_mm_s noise)
  double sigma_velocity_mm_s = 50.0;
};

struct SimSensorsConfig {
  bool localisation_enabled = false;
  LocalisationSimParams localisation;
  bool detector_enabled = false;
  DetectorSimParams detector;
};

/// Reads the `localisation` and `detector` entries of the parameters file's `sim:` mapping
/// (other keys of it are left to the caller's own check). Throws nav::Error at FILE:LINE:COL.
SimSensorsConfig read_sim_sensors(const yamlio::Reader& reader, const YAML::Node& sim);
/// One entry each (the value of `sim.localisation`, `sim.detector`).
LocalisationSimParams read_sim_localisation(const yamlio::Reader& reader, const YAML::Node& node);
DetectorSimParams read_sim_detector(const yamlio::Reader& reader, const YAML::Node& node);

/// A true robot the detector looks at.
struct SimRobot {
  int id = 0;
  double x_mm = 0.0;
  double y_mm = 0.0;
  double radius_mm = 0.0;
  double vx_mm_s = 0.0;
  double vy_mm_s = 0.0;
};

struct SimSensorStats {
  std::uint64_t samples = 0;  ///< taken (before dropouts)
  std::uint64_t dropped = 0;  ///< lost (dropout, outage) or a full queue
  std::uint64_t outliers = 0;
  std::uint64_t delivered = 0;
  std::uint64_t missed = 0;  ///< detector: robots left out of a report
};

/// Messages on their way from a simulated sensor: each is delivered latency_s after the time it
/// was taken (t_s), oldest first. Fixed capacity, no allocation.
template <class Message, std::size_t N>
class DelayLine {
 public:
  bool full() const noexcept { return count_ == N; }
  /// Queues `m`; false (and nothing queued) when full.
  bool push(const Message& m) noexcept {
    if (full()) return false;
    queue_[(head_ + count_) % N] = m;
    ++count_;
    return true;
  }
  /// The oldest message into `out` once latency_s has passed since it was taken.
  bool pop_due(double now_s, double latency_s, Message& out) noexcept {
    if (count_ == 0 || queue_[head_].t_s + latency_s > now_s + 1e-9) return false;
    out = queue_[head_];
    head_ = (head_ + 1) % N;
    --count_;
    return true;
  }

 private:
  std::array<Message, N> queue_{};
  std::size_t head_ = 0, count_ = 0;
};

class SimLocalisation {
 public:
  SimLocalisation(const LocalisationSimParams& params, std::uint64_t seed);

  /// Call once per cycle with the true pose now. Samples when a period has passed, and
  /// returns true with `out` when a sample is due (its t_s is when it was taken). At most one
  /// message per call; a backlog is delivered on the next calls.
  bool step(double now_s, const geometry::Pose& truth, PoseMessage& out) noexcept;
  const SimSensorStats& stats() const noexcept { return stats_; }

 private:
  LocalisationSimParams params_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  double next_sample_s_ = -1.0;
  DelayLine<PoseMessage, 64> queue_;
  SimSensorStats stats_;
};

class SimDetector {
 public:
  SimDetector(const DetectorSimParams& params, std::uint64_t seed);

  /// As SimLocalisation::step, for the robots now (at most kMaxRobots are looked at).
  bool step(double now_s, std::span<const SimRobot> truth, RobotsMessage& out) noexcept;
  const SimSensorStats& stats() const noexcept { return stats_; }

 private:
  DetectorSimParams params_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  double next_sample_s_ = -1.0;
  DelayLine<RobotsMessage, 32> queue_;
  SimSensorStats stats_;
};

}  // namespace nav::sensing
