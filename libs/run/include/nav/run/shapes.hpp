#pragma once
// What the run loop needs per robot shape and per leg, built once at set-up (allocates, may
// throw): the collision worlds (outline grown by the safety margin, by part of it for a
// stalled robot, and the exact outline), the tangent graph and its planner; and each leg's
// navigation function (the bundle's for a named goal, planning::goal_nav_function for a goal
// given by coordinates).

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "nav/collision/moving_discs.hpp"
#include "nav/collision/world.hpp"
#include "nav/dwa/docking.hpp"
#include "nav/map/bundle.hpp"
#include "nav/planning/path_planner.hpp"
#include "nav/planning/tangent_graph.hpp"
#include "nav/run/mission.hpp"
#include "nav/run/params.hpp"

namespace nav::run {

/// The safety margin is a buffer against what the controller does not model (slip, latency).
/// Once that has eaten into it, the grown outline overlaps an obstacle and only motions that do
/// not deepen the overlap stay admissible; wedged between two obstacles nothing useful is left
/// and the robot freezes (found by the soak). A robot that stalls so plans with this share of
/// the margin for the stall watch's few seconds.
inline constexpr double kStalledMarginShare = 0.5;

/// The margins between the safety margin and its bound are built in steps of this (mm): the
/// margin the uncertainty asks for is rounded up to the next step.
inline constexpr double kMarginStep_mm = 5.0;

struct ShapeRuntime {
  collision::CollisionWorld world;  ///< the controller's: outline grown by the safety margin
  /// Outlines grown by safety_margin_mm + k·kMarginStep_mm (k = 1, 2, ...) up to the bound
  /// (params.max_safety_margin_mm), for a margin that follows the pose uncertainty.
  std::vector<collision::CollisionWorld> wider;
  std::vector<double> wider_mm;  ///< their margins
  double base_margin_mm = 0.0;
  /// Outline grown by kStalledMarginShare of the margin (when the margin is > 0).
  std::optional<collision::CollisionWorld> stalled;
  collision::CollisionWorld exact;  ///< the real outline (true-pose clearance in simulation)
  collision::CollisionWorld dock;   ///< outline grown by RunParams::dock_margin_mm (docking)
  /// Outlines grown by dwa::kRoomierDockMargins_mm (those wider than the docking margin),
  /// widest first: a docking approach is searched with these before `dock`, so that the plan
  /// keeps what room there is (dwa::plan_dock_with_room; the run still checks it with `dock`).
  std::vector<collision::CollisionWorld> roomier_dock;
  planning::TangentGraph graph;
  std::unique_ptr<planning::PathPlanner> planner;
  double radius_mm = 0.0;  ///< circumcircle radius: the planner's clearance
  /// The moving discs' check (tracked robots), on the real outline: the discs are grown by the
  /// margin instead.
  std::unique_ptr<collision::MovingDiscCheck> disc_check;

  /// The world to plan with at `pose` for a margin of margin_mm: the smallest built margin at
  /// least that wide (the widest past the bound), unless the robot stalled with the grown
  /// outline overlapping an obstacle there (then the stalled one).
  const collision::CollisionWorld& world_at(const geometry::Pose& pose, bool stalled_now,
                                            double margin_mm) const;
  /// The margin world_at gives for margin_mm when not stalled.
  double margin_at(double margin_mm) const;
};

/// The runtimes of a set of robot shapes, built at set-up (allocates, may throw). The service
/// builds every shape of the bundle (a goal may ask for any); a mission only the ones it uses.
class ShapeSet {
 public:
  /// Throws nav::Error for a shape the bundle lacks.
  ShapeSet(const map::Bundle& bundle, const std::vector<std::string>& names,
           const RunParams& params);
  ShapeRuntime* find(const std::string& name);
  const ShapeRuntime* find(const std::string& name) const;
  ShapeRuntime& at(const std::string& name) { return shapes_.at(name); }
  const ShapeRuntime& at(const std::string& name) const { return shapes_.at(name); }
  std::vector<std::string> names() const;

 private:
  std::map<std::string, ShapeRuntime> shapes_;
};

/// A leg ready to be followed: its shape's runtime, its NF (null where the leg's ranking needs
/// none) and its docking plan. Made outside the control cycle (allocates, may throw).
struct PreparedLeg {
  Leg leg;
  ShapeRuntime* shape = nullptr;
  const map::NavGrid* bundle_grid = nullptr;  ///< the bundle's NF of a named goal
  std::optional<map::NavGrid> computed_grid;  ///< the NF computed for a goal by coordinates
  dwa::DockPlan dock;                         ///< Kind::none when the leg needs no docking
  const map::NavGrid* grid() const { return computed_grid ? &*computed_grid : bundle_grid; }
};

/// Prepares `leg` starting from `from` with the runtime of its shape in `shapes`. `planner` is
/// the tangent-graph planner of that shape that the docking plan asks whether its pre-dock pose
/// is reachable (the caller's own: a planner is not shared between threads). Throws nav::Error
/// "WHAT cannot be docked for shape 'S': REASON" for a goal that needs docking and has no
/// approach.
PreparedLeg prepare_leg(const map::Bundle& bundle, ShapeSet& shapes, const Leg& leg,
                        geometry::Vec2 from, const RunParams& params,
                        planning::PathPlanner& planner, const std::string& what);

/// Every shape a mission uses, each leg's NF (null where the leg's ranking needs none) and
/// docking plan. Throws nav::Error for a leg that needs docking and has no approach.
class MissionGeometry {
 public:
  /// Throws nav::Error for a shape the bundle lacks, or a goal that needs docking and has no
  /// approach (the reason).
  MissionGeometry(const map::Bundle& bundle, const Mission& mission, const geometry::Pose& start,
                  const RunParams& params);

  ShapeRuntime& shape(const std::string& name) { return shapes_.at(name); }
  const ShapeRuntime& shape(const std::string& name) const { return shapes_.at(name); }
  ShapeSet& shapes() { return shapes_; }
  /// The runtime of leg i's shape, looked up once at set-up (no string look-up per cycle).
  ShapeRuntime& leg_shape(std::size_t leg) const { return *legs_[leg].shape; }
  const map::NavGrid* leg_grid(std::size_t leg) const { return legs_[leg].grid(); }
  /// Leg i's docking plan (Kind::none when it needs none; never impossible: the constructor
  /// throws nav::Error with the reason then).
  const dwa::DockPlan& leg_dock(std::size_t leg) const { return legs_[leg].dock; }
  const PreparedLeg& leg(std::size_t i) const { return legs_[i]; }
  std::size_t size() const { return legs_.size(); }

 private:
  ShapeSet shapes_;
  std::vector<PreparedLeg> legs_;
};

}  // namespace nav::run
