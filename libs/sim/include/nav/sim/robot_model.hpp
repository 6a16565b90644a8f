#pragma once
// A differential-drive robot as the controller would meet it (Maróti et al., Section VI): wheels
// that follow their setpoints late (command latency) and no faster than their acceleration
// limit, ground contact that slips a little (seeded noise), and encoders that count whole ticks.
// The controller sees only the encoders, so its dead-reckoned pose drifts from the true one.

#include <array>
#include <cstdint>
#include <random>

#include "nav/geometry/vec2.hpp"
#include "nav/sim/truth.hpp"

namespace nav::sim {

struct RobotModelParams {
  double wheel_base_mm = 280.0;
  double max_wheel_speed_mm_s = 400.0;
  double max_wheel_accel_mm_s2 = 1000.0;
  double latency_s = 0.0;     ///< a setpoint takes effect this long after it is sent
  double ticks_per_mm = 0.0;  ///< encoder resolution; 0: exact encoders
  /// Relative ground-speed error of each wheel (standard deviation; slip and uneven wear), drawn
  /// afresh every slip_period_s: the wheel turns at its speed, the robot moves at (1 + e) times it.
  double slip_stddev = 0.0;
  double slip_period_s = 0.1;
  double step_s = 0.001;  ///< physics integration step
  std::uint64_t seed = 1;
};

/// Wheel order: 0 left, 1 right.
class RobotModel final : public GroundTruth {
 public:
  RobotModel(const RobotModelParams& params, const geometry::Pose& start);

  /// Sends wheel setpoints (mm/s, + forward) at the current model time.
  void command(double left_mm_s, double right_mm_s);
  /// Advances the physics by dt_s.
  void advance(double dt_s);

  double time_s() const { return time_s_; }
  geometry::Pose true_pose() const override { return pose_; }
  /// Wheel surface speeds (what the motors do, not what the ground does).
  double wheel_speed_mm_s(int wheel) const override {
    return speed_[static_cast<std::size_t>(wheel)];
  }
  /// Encoder reading of a wheel's travel since start, quantised to whole ticks.
  double encoder_mm(int wheel) const;
  /// Places the robot (tests, recovery scenarios); wheels stop.
  void reset(const geometry::Pose& pose);
  const RobotModelParams& params() const { return params_; }

 private:
  void step(double dt_s);

  RobotModelParams params_;
  geometry::Pose pose_;
  double time_s_ = 0.0;
  std::array<double, 2> speed_{};   // wheel surface speed
  std::array<double, 2> travel_{};  // wheel travel (what the encoder counts)
  std::array<double, 2> slip_{};    // current relative ground-speed error
  double next_slip_s_ = 0.0;
  // Pending setpoints (time they apply, values): a small ring, latency / cycle is a few entries.
  struct Pending {
    double apply_s;
    double left, right;
  };
  std::array<Pending, 64> pending_{};
  std::size_t pending_head_ = 0, pending_count_ = 0;
  std::array<double, 2> target_{};
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
};

}  // namespace nav::sim
