#include "nav/run/opponents.hpp"

#include <algorithm>

#include "nav/collision/moving_discs.hpp"
#include "nav/geometry/polygon.hpp"

namespace nav::run {

bool OpponentDiscs::add(geometry::Vec2 center, double radius_mm, double grow_mm) {
  if (count_ == kCapacity) return false;
  const std::size_t i = count_++;
  geometry::disc_polygon(center, radius_mm, true_[i]);
  geometry::disc_polygon(center, radius_mm + grow_mm, grown_[i]);
  controller_[i].polygon = grown_[i];
  planner_[i] = planning::MovingObstacle{center, radius_mm, {}};
  return true;
}

bool OpponentDiscs::add_moving(geometry::Vec2 center, double radius_mm,
                               geometry::Vec2 velocity_mm_s, double sweep_s) {
  if (!add(center, radius_mm, 0.0)) return false;
  const std::size_t i = count_ - 1;
  const int k = collision::capsule_polygon(center, center + velocity_mm_s * sweep_s, radius_mm,
                                           kCapsuleSides, capsule_[i]);
  if (k > 0) planner_[i].polygon = std::span<const geometry::Vec2>(capsule_[i].data(), k);
  return true;
}

sensing::SimRobot ScriptedOpponent::step(double t_s, geometry::Vec2 robot_at) {
  const OpponentPlayer::Step step = player_.step(t_s, robot_at);
  geometry::Vec2 velocity{0.0, 0.0};
  if (step.dt_s > 0.0 && std::isfinite(last_.x)) velocity = (step.position - last_) / step.dt_s;
  last_ = step.position;
  return {id_, step.position.x, step.position.y, script_->radius_mm, velocity.x, velocity.y};
}

double approach_while_stopping_mm(double speed_mm_s, double robot_speed_mm_s,
                                  double max_accel_mm_s2, double cycle_s, double latency_s) {
  const double stop_s = robot_speed_mm_s / max_accel_mm_s2 + cycle_s + std::max(0.0, latency_s);
  return speed_mm_s * stop_s;
}

}  // namespace nav::run
