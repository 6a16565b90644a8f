#include "nav/sim/robot_model.hpp"

#include <algorithm>
#include <cmath>

#include "nav/geometry/kinematics.hpp"

namespace nav::sim {

RobotModel::RobotModel(const RobotModelParams& params, const geometry::Pose& start)
    : params_(params), pose_(start), rng_(params.seed) {}

void RobotModel::reset(const geometry::Pose& pose) {
  pose_ = pose;
  speed_ = {0.0, 0.0};
  target_ = {0.0, 0.0};
  pending_count_ = 0;
}

void RobotModel::command(double left_mm_s, double right_mm_s) {
  const double v = params_.max_wheel_speed_mm_s;
  const Pending p{time_s_ + params_.latency_s, std::clamp(left_mm_s, -v, v),
                  std::clamp(right_mm_s, -v, v)};
  if (pending_count_ == pending_.size()) {  // a flood of setpoints: keep the newest
    pending_head_ = (pending_head_ + 1) % pending_.size();
    --pending_count_;
  }
  pending_[(pending_head_ + pending_count_) % pending_.size()] = p;
  ++pending_count_;
}

void RobotModel::advance(double dt_s) {
  double left = dt_s;
  while (left > 1e-12) {
    const double h = std::min(params_.step_s, left);
    step(h);
    left -= h;
  }
}

void RobotModel::step(double h) {
  while (pending_count_ > 0 && pending_[pending_head_].apply_s <= time_s_ + 1e-12) {
    target_ = {pending_[pending_head_].left, pending_[pending_head_].right};
    pending_head_ = (pending_head_ + 1) % pending_.size();
    --pending_count_;
  }
  if (params_.slip_stddev > 0 && time_s_ >= next_slip_s_) {
    slip_ = {params_.slip_stddev * noise_(rng_), params_.slip_stddev * noise_(rng_)};
    next_slip_s_ = time_s_ + params_.slip_period_s;
  }
  std::array<double, 2> ground{};
  const double dv = params_.max_wheel_accel_mm_s2 * h;
  for (std::size_t i = 0; i < 2; ++i) {
    const double before = speed_[i];
    speed_[i] = std::clamp(target_[i], before - dv, before + dv);
    const double mean = 0.5 * (before + speed_[i]);
    travel_[i] += mean * h;
    ground[i] = mean * (1.0 + slip_[i]) * h;
  }
  pose_ = geometry::advance_wheels(pose_, ground[0], ground[1], params_.wheel_base_mm);
  time_s_ += h;
}

double RobotModel::encoder_mm(int wheel) const {
  const double t = travel_[static_cast<std::size_t>(wheel)];
  if (params_.ticks_per_mm <= 0) return t;
  return std::floor(t * params_.ticks_per_mm) / params_.ticks_per_mm;
}

}  // namespace nav::sim
