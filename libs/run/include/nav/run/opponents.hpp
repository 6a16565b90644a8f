#pragma once
// Other robots on the table as the run loop hands them on, in one place: for the controller's
// collision check each is a circumscribed polygon grown by how far it can come while the robot
// stops (the check takes obstacles as standing still during a query), for the tangent-graph
// planner a disc, and for the simulation's true clearance its real outline. Fixed capacity, no
// allocation per cycle.

#include <array>
#include <cmath>
#include <cstddef>
#include <span>

#include "nav/collision/free_distance.hpp"
#include "nav/geometry/vec2.hpp"
#include "nav/planning/path_planner.hpp"
#include "nav/run/mission.hpp"
#include "nav/sensing/sim_sensors.hpp"

namespace nav::run {

class OpponentDiscs {
 public:
  static constexpr std::size_t kCapacity = 4;
  static constexpr std::size_t kSides = 16;  ///< polygon sides of a disc

  void clear() { count_ = 0; }
  /// Adds a robot at `center` of radius_mm; the controller sees it grown by grow_mm. Returns
  /// false (and adds nothing) when kCapacity robots are already in.
  bool add(geometry::Vec2 center, double radius_mm, double grow_mm);
  /// A tracked robot moving at velocity_mm_s: the planner sees the capsule its disc sweeps over
  /// sweep_s (the controller follows it as a moving disc, not through for_controller()).
  bool add_moving(geometry::Vec2 center, double radius_mm, geometry::Vec2 velocity_mm_s,
                  double sweep_s);

  std::size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }
  std::span<const collision::MovingObstacle> for_controller() const {
    return {controller_.data(), count_};
  }
  std::span<const planning::MovingObstacle> for_planner() const {
    return {planner_.data(), count_};
  }
  /// The i-th robot's real outline (the circumscribed polygon of its disc).
  std::span<const geometry::Vec2> outline(std::size_t i) const { return true_[i]; }
  geometry::Vec2 center(std::size_t i) const { return planner_[i].center; }
  double radius(std::size_t i) const { return planner_[i].radius_mm; }  ///< not grown

 private:
  using DiscPolygon = std::array<geometry::Vec2, kSides>;
  std::array<DiscPolygon, kCapacity> true_{}, grown_{};
  static constexpr int kCapsuleSides = 12;
  std::array<std::array<geometry::Vec2, 2 * kCapsuleSides>, kCapacity> capsule_{};
  std::array<collision::MovingObstacle, kCapacity> controller_{};
  std::array<planning::MovingObstacle, kCapacity> planner_{};
  std::size_t count_ = 0;
};

/// A scripted opponent as the simulation plays it (the loop with --bus sim, nav-sim): where its
/// script puts it each step against the robot's true position, and how fast it goes. `script`
/// must outlive it. No allocation.
class ScriptedOpponent {
 public:
  ScriptedOpponent(const OpponentScript& script, int id)
      : script_(&script), player_(script), id_(id) {}
  /// The opponent at t_s (the detector's id, its centre, radius and velocity).
  sensing::SimRobot step(double t_s, geometry::Vec2 robot_at);

 private:
  const OpponentScript* script_;
  OpponentPlayer player_;
  int id_;
  geometry::Vec2 last_{NAN, NAN};
};

/// How far an obstacle moving at speed_mm_s comes while the robot, now at robot_speed_mm_s,
/// brakes to a stop (at its acceleration limit), plus a cycle and the command latency.
double approach_while_stopping_mm(double speed_mm_s, double robot_speed_mm_s,
                                  double max_accel_mm_s2, double cycle_s, double latency_s);

}  // namespace nav::run
