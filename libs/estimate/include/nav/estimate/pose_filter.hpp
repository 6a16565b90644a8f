#pragma once
// The robot's pose estimate: an extended Kalman filter on (x, y, θ) driven by the wheel odometry
// and corrected by absolute measurements (beacons, lidar on the table's posts). See
// docs/sensing.md for the model.
//
// - predict(): one odometry increment (the per-cycle wheel travel, mm), the same midpoint-arc
//   integration as geometry::advance_arc; process noise from the wheel travel: each wheel's travel
//   has variance wheel_variance_mm2_per_mm × |travel| (independent wheels).
// - correct(): an absolute measurement of (x, y) or (x, y, θ), each with its σ, stamped on the
//   monotonic clock in seconds. A measurement older than the latest odometry (a sensor's latency)
//   is applied at its own time from a fixed ring of the recent odometry increments and
//   measurements, and the estimate is replayed forward; one older than max_delay_s (or than the
//   history holds) is rejected and counted. A χ² gate on the innovation rejects outliers.
// - Never allocates after construction, never throws (fixed-size Eigen matrices, std::array).
//
// Times are doubles in seconds on one monotonic clock (e.g. nav::can::seconds of a MonoTime's
// time_since_epoch()); the filter only compares and subtracts them.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>

#include "nav/geometry/vec2.hpp"

namespace nav::estimate {

struct PoseFilterParams {
  double wheel_base_mm = 0.0;  ///< distance between the wheels' contact points (> 0)
  /// Process noise: variance of one wheel's travel per mm travelled (mm²/mm). 0.01 gives
  /// σ = 1 mm after 100 mm, 3.2 mm after 1 m per wheel (random walk).
  double wheel_variance_mm2_per_mm = 0.01;
  /// Extra heading noise per rad turned (rad²/rad): slip while turning that the wheels miss.
  double turn_variance_rad2_per_rad = 1e-4;
  /// σ of the start pose, each axis: a robot set down against its start area's borders (a jig),
  /// as teams do. It was 10 mm: the first fix then moved the estimate by 80 % of its error, and
  /// a 4σ fix (one run in a thousand) left it 16 mm off (docs/sensing.md). Placed farther off,
  /// the fixes are rejected at first and the relocalisation (below) takes over.
  double initial_sigma_xy_mm = 5.0;
  double initial_sigma_theta_rad = 0.017;  ///< σ of the start heading (about 1°)
  /// Measurements older than this (relative to the latest odometry) are rejected as too old.
  double max_delay_s = 0.2;
  /// χ² gate: a measurement whose squared Mahalanobis innovation exceeds the quantile of this
  /// probability (2 dof for x, y; 3 dof with θ) is rejected as an outlier. 0.99: 9.21 / 11.34.
  double gate_probability = 0.99;
  /// Localised while the last accepted measurement is at most this old; dead reckoning after.
  double localised_timeout_s = 0.5;
  /// Relocalisation: after this many gate rejections in a row whose innovations agree with each
  /// other (within 3·√2 σ of the measurement + 10 mm), the estimate is the one that is wrong (a
  /// robot placed off its start by more than the gate allows, a wheel that slipped): the
  /// position moves by the latest innovation and its σ becomes the measurement's. Outliers in
  /// random directions do not agree and stay rejected; a sensor lying by the same offset for
  /// this many measurements is believed. 0: never.
  int relocalise_after = 5;
};

/// One control cycle's wheel travel (mm, + forward), ending at t_s.
struct OdometryIncrement {
  double t_s = 0.0;
  double left_mm = 0.0;
  double right_mm = 0.0;
};

/// An absolute pose measurement in the world frame. has_theta false: position only.
struct PoseMeasurement {
  double t_s = 0.0;  ///< when the pose was true (the sensor's time, on our monotonic clock)
  double x_mm = 0.0;
  double y_mm = 0.0;
  double theta_rad = 0.0;
  bool has_theta = false;
  double sigma_xy_mm = 5.0;       ///< σ of x and of y (> 0)
  double sigma_theta_rad = 0.01;  ///< σ of θ (> 0 when has_theta)
};

enum class MeasurementVerdict : std::uint8_t {
  accepted = 0,
  rejected_gate = 1,     ///< χ² outlier
  rejected_too_old = 2,  ///< older than max_delay_s or than the history
  rejected_invalid = 3,  ///< non-finite value, σ <= 0
};
const char* to_string(MeasurementVerdict verdict);

enum class LocalisationStatus : std::uint8_t {
  localised = 0,       ///< an accepted measurement within localised_timeout_s
  dead_reckoning = 1,  ///< none for longer (or never): σ grows with the travel
};
const char* to_string(LocalisationStatus status);

struct PoseEstimate {
  double t_s = 0.0;  ///< time of the latest odometry increment
  geometry::Pose pose;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  ///< (x mm, y mm, θ rad)
  double sigma_x_mm = 0.0;
  double sigma_y_mm = 0.0;
  double sigma_theta_rad = 0.0;
  /// √ of the largest eigenvalue of the position covariance: the 1-σ radius to grow margins by.
  double sigma_position_mm = 0.0;
  LocalisationStatus status = LocalisationStatus::dead_reckoning;
  /// t_s minus the time of the last accepted measurement (infinity before the first one).
  double since_measurement_s = 0.0;
};

struct PoseFilterCounters {
  std::uint64_t predictions = 0;
  std::uint64_t accepted = 0;
  std::uint64_t rejected_gate = 0;
  std::uint64_t rejected_too_old = 0;
  std::uint64_t rejected_invalid = 0;  ///< measurements and odometry increments
  std::uint64_t replays = 0;           ///< late measurements applied with a replay
  std::uint64_t replayed_steps = 0;    ///< history entries re-applied by those replays
  /// Measurements that changed their verdict (accepted ↔ rejected by the gate) in a replay:
  /// an earlier one arriving late moved the estimate. The counts above follow the change.
  std::uint64_t verdict_changes = 0;
  std::uint64_t relocalised = 0;  ///< relocalisations (above); their measurement counts accepted
};

/// χ² quantile of `probability` for 2 or 3 degrees of freedom (closed-form CDFs, bisection).
double chi_square_quantile(int dof, double probability);

class PoseFilter {
 public:
  /// History entries (odometry increments and measurements): 200 ms at 1 kHz plus measurements.
  static constexpr std::size_t kHistory = 256;

  PoseFilter(const PoseFilterParams& params, const geometry::Pose& start, double t_s) noexcept;

  /// Restarts from `start` with the initial σ; clears the history (not the counters).
  void reset(const geometry::Pose& start, double t_s) noexcept;
  /// Restarts from `start` with the given covariance.
  void reset(const geometry::Pose& start, const Eigen::Matrix3d& covariance, double t_s) noexcept;

  /// Folds in one odometry increment. A non-finite one is ignored and counted; a time before
  /// the latest one is taken as the latest (the increment still moves the robot).
  void predict(const OdometryIncrement& increment) noexcept;
  /// Applies an absolute measurement at its own time (replaying the history when it is late).
  /// A measurement newer than the latest odometry is applied to the latest estimate.
  MeasurementVerdict correct(const PoseMeasurement& measurement) noexcept;

  PoseEstimate estimate() const noexcept;
  const geometry::Pose& pose() const noexcept { return pose_; }
  const Eigen::Matrix3d& covariance() const noexcept { return cov_; }
  const PoseFilterCounters& counters() const noexcept { return counters_; }
  const PoseFilterParams& params() const noexcept { return params_; }
  /// The gate thresholds in use (squared Mahalanobis distance) for 2 and 3 dof.
  double gate_2dof() const noexcept { return gate2_; }
  double gate_3dof() const noexcept { return gate3_; }
  /// Entries in the history ring.
  std::size_t history_size() const noexcept { return count_; }

 private:
  struct State {
    geometry::Pose pose;
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    double t_s = 0.0;
    /// Fraction of the next odometry increment already applied (a measurement inside it).
    double consumed = 0.0;
    double last_accept_s = 0.0;
    bool ever_accepted = false;
  };
  struct Entry {
    bool is_measurement = false;
    OdometryIncrement odometry;
    PoseMeasurement measurement;
    bool accepted = false;
    State after;  ///< the filter state after this entry
  };

  Entry& at(std::size_t i) noexcept { return ring_[(head_ + i) % kHistory]; }
  const Entry& at(std::size_t i) const noexcept { return ring_[(head_ + i) % kHistory]; }
  const State& state_before(std::size_t i) const noexcept {
    return i == 0 ? base_ : at(i - 1).after;
  }
  void push_back(const Entry& e) noexcept;
  void apply_odometry(State& s, const OdometryIncrement& inc, double fraction) const noexcept;
  bool apply_measurement(State& s, const PoseMeasurement& m) const noexcept;
  void apply_entry(State& s, std::size_t index) noexcept;
  void note_verdict_change(bool now_accepted) noexcept;
  /// After a gate rejection: true when it relocalised (relocalise_after).
  bool relocalise(const PoseMeasurement& m, const State& at_measurement) noexcept;
  void load(const State& s) noexcept;
  State current() const noexcept;

  PoseFilterParams params_;
  double gate2_ = 0.0, gate3_ = 0.0;
  geometry::Pose pose_;
  Eigen::Matrix3d cov_ = Eigen::Matrix3d::Zero();
  double t_s_ = 0.0;
  double consumed_ = 0.0;
  double last_accept_s_ = 0.0;
  bool ever_accepted_ = false;
  double last_odometry_t_s_ = 0.0;  ///< time of the newest odometry entry (or the reset time)
  std::array<Entry, kHistory> ring_{};
  std::size_t head_ = 0, count_ = 0;
  State base_;  ///< the state before the ring's oldest entry
  PoseFilterCounters counters_;
  int rejected_in_a_row_ = 0;       ///< gate rejections since the last acceptance, agreeing
  geometry::Vec2 last_innovation_;  ///< the latest rejected measurement's (x, y) innovation
};

}  // namespace nav::estimate
