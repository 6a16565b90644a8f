#pragma once
// Docking: reaching a goal pose inside the circumcircle clearance, where the tangent graph (which
// plans for the circumcircle) cannot lead and turning on the spot would sweep the outline into an
// obstacle. See docs/docking.md.
//
// - plan_dock (set-up, no allocation but the reason's text): whether the goal needs docking (a
//   full turn on the spot there with the controller's outline, grown by the safety margin, is
//   not free), and if so the approach: a straight line or a gentle arc (radius >= 300 mm) that
//   leads into the goal at its heading (or, where none does, at a heading the robot can turn
//   from to the goal's on the spot), forward or in reverse, searched out of the goal with the
//   exact three-step check on the outline grown by the docking margin; the pre-dock pose is the
//   nearest point on it where the robot can turn freely, plus a slack. Where no single stretch
//   has one: two, with a turn on the spot at a junction on the way in (DockPlan::via). No
//   approach: the reason, naming what blocks it.
// - dock_command (every cycle of the approach, no allocation): the wheel speeds that follow the
//   approach into the goal, slowly, braking to stop at it; checked against the walls by the same
//   exact check.

#include <functional>
#include <span>
#include <string>
#include <vector>

#include "nav/collision/free_distance.hpp"
#include "nav/collision/world.hpp"
#include "nav/dwa/window.hpp"
#include "nav/geometry/vec2.hpp"
#include "nav/map/bundle.hpp"

namespace nav::dwa {

/// nav-run's default docking margin (mm, RunParams::dock_margin_mm): the outline is grown by
/// this on the approach instead of the safety margin.
inline constexpr double kDefaultDockMargin_mm = 2.0;

/// The approach's pre-dock pose lies up to this much beyond the first point where the robot can
/// turn freely (mm): the approach corrects the pre-dock pose's error on the way in (a lateral
/// error of 8 mm takes about 100 mm), and the tangent graph and the controller's margin need some
/// room there.
inline constexpr double kPredockSlack_mm = 150.0;
/// Approaches longer than this are not searched (mm): a goal that deep in a pocket is refused.
inline constexpr double kMaxApproach_mm = 1500.0;
inline constexpr double kApproachStep_mm = 5.0;
/// The approaches searched: straight, then arcs of these curvatures (1/mm) either way.
/// Where no approach arrives at the goal's heading: arrival headings this far off it (either
/// way), the nearest first, with the turn on the spot from there to the goal's heading free.
inline constexpr double kArrivalOffsets_deg[] = {0, 10, 20, 30, 45, 60, 90, 120, 150, 180};
inline constexpr double kApproachCurvatures_per_mm[] = {0.0,         1.0 / 2000.0, 1.0 / 1000.0,
                                                        1.0 / 600.0, 1.0 / 400.0,  1.0 / 300.0};

/// One stretch of an approach: a straight line or an arc that ends at `entry`, driven forward
/// or in reverse, `length_mm` long.
struct DockSegment {
  geometry::Pose entry;
  bool reverse = false;
  double curvature_per_mm = 0.0;  ///< > 0: its centre on the robot's left; 0: straight
  double length_mm = 0.0;
};

/// Where no single stretch into the goal leaves room to turn, a junction on it, this far from
/// the goal at most (mm), where the robot turns on the spot by part of a turn (these, either
/// way, the smallest first) onto a second stretch that leads out to a pre-dock pose.
inline constexpr double kMaxJunction_mm = 300.0;
inline constexpr double kJunctionStep_mm = 20.0;
inline constexpr double kJunctionTurns_deg[] = {15, 30, 45, 60, 75, 90, 105, 120, 135, 150, 165};

struct DockPlan {
  enum class Kind { none, forward, reverse, impossible };
  Kind kind = Kind::none;
  /// forward / reverse: where the approach ends, the goal's position at the heading it arrives
  /// with (the goal's, or one it turns from to the goal's on the spot).
  geometry::Pose entry;
  geometry::Pose predock;    ///< forward / reverse: where the approach starts, and its heading
  double approach_mm = 0.0;  ///< from the pre-dock pose to the goal, along the approach
  /// The approach's curvature (1/mm; > 0: its centre on the robot's left; 0: straight).
  double curvature_per_mm = 0.0;
  /// Two stretches: the pre-dock pose leads along `outer` to a junction on the approach into
  /// the goal (outer.entry: there, at the heading it arrives with), where the robot turns on the
  /// spot to the approach's heading; then the approach (entry, curvature_per_mm, kind) of
  /// approach_mm into the goal. The pre-dock pose is then outer's start.
  bool via = false;
  DockSegment outer;
  /// impossible: why, naming what blocks each way. Empty otherwise.
  std::string reason;
  bool needed() const { return kind == Kind::forward || kind == Kind::reverse; }
  bool reverse() const { return kind == Kind::reverse; }
  /// The stretch into the goal.
  DockSegment inner() const { return {entry, reverse(), curvature_per_mm, approach_mm}; }
  /// The stretch the robot starts on at the pre-dock pose.
  DockSegment first() const { return via ? outer : inner(); }
  /// Along the whole approach, from the pre-dock pose (mm).
  double total_mm() const { return approach_mm + (via ? outer.length_mm : 0.0); }
};

/// The docking plan for `goal` (its heading): needed when the robot cannot turn a full turn
/// there with `controller_world` (the outline grown by the safety margin); the approach searched
/// with `dock_world` (grown by the docking margin). Of the approaches found, the shortest (the
/// straight one, then the gentler arc, on a tie), with up to 50 mm added for a pre-dock pose far
/// from `from` (where the robot comes from); allow_reverse false searches only forward.
/// `obstacle_names` (Bundle::obstacles, whose indices the worlds' pieces carry; may be empty)
/// name what blocks.
/// `reachable` (may be empty): whether the robot can get to a pre-dock position from `from`
/// (the tangent graph); approaches whose pre-dock pose it cannot reach are passed over.
DockPlan plan_dock(const collision::CollisionWorld& controller_world,
                   const collision::CollisionWorld& dock_world, const geometry::Pose& goal,
                   geometry::Vec2 from, bool allow_reverse,
                   std::span<const map::ObstacleGeometry> obstacle_names = {},
                   const std::function<bool(geometry::Vec2)>& reachable = {});

/// Margins (mm, widest first) an approach is searched with before the docking margin, those
/// wider than it: the plan keeps the room the goal leaves (docs/docking.md).
inline constexpr double kRoomierDockMargins_mm[] = {8.0, 4.0};

/// The outlines of `shape` grown by each of kRoomierDockMargins_mm wider than dock_margin_mm,
/// widest first (set-up: allocates).
std::vector<collision::CollisionWorld> roomier_dock_worlds(const map::Bundle& bundle,
                                                           const std::string& shape,
                                                           double dock_margin_mm);

/// plan_dock with each of `roomier` (roomier_dock_worlds) in turn, then with dock_world: the
/// first that finds an approach gives the plan (the run checks it with dock_world). What nav-run
/// plans, and nav-render draws.
DockPlan plan_dock_with_room(const collision::CollisionWorld& controller_world,
                             std::span<const collision::CollisionWorld> roomier,
                             const collision::CollisionWorld& dock_world,
                             const geometry::Pose& goal, geometry::Vec2 from, bool allow_reverse,
                             std::span<const map::ObstacleGeometry> obstacle_names = {},
                             const std::function<bool(geometry::Vec2)>& reachable = {});

/// Whether the robot can turn a whole revolution on the spot at `at` without touching.
bool turns_freely(const collision::CollisionWorld& world, geometry::Vec2 at);

/// The pose `s_mm` before the entry pose along a stretch (where the robot is then).
geometry::Pose approach_pose(const DockSegment& segment, double s_mm);
/// The same on the stretch into the goal.
inline geometry::Pose approach_pose(const DockPlan& plan, double s_mm) {
  return approach_pose(plan.inner(), s_mm);
}

struct DockLimits {
  double speed_mm_s = 150.0;   ///< along the approach
  double accel_mm_s2 = 500.0;  ///< the approach brakes at this (below the robot's limit)
  double wheel_base_mm = 0.0;
  double max_wheel_accel_mm_s2 = 0.0;  ///< the robot's: the command changes by at most this
  double cycle_s = 0.02;
};

struct DockStep {
  dwa::WheelSpeeds command{0.0, 0.0};
  double remaining_mm = 0.0;  ///< along the approach to the goal (< 0: past it)
  double lateral_mm = 0.0;    ///< off the approach (signed, > 0 left of the travel direction)
  bool blocked = false;       ///< the walls leave less room than it needs to stop: braking
};

/// One cycle of a stretch of an approach into its entry pose from `pose` at `measured` wheel
/// speeds: a speed along the approach that brakes to stop there (and backs up when past it), a
/// heading that follows the approach and steers back onto it, both within the wheels' acceleration;
/// the motion is checked for its stopping distance plus a cycle against `world` (and `moving`).
/// `entry` (may be null: segment.entry) ends the approach elsewhere on its line or arc (backing
/// out along it).
DockStep dock_command(const collision::CollisionWorld& world, const DockSegment& segment,
                      const geometry::Pose& pose, dwa::WheelSpeeds measured,
                      const DockLimits& limits,
                      std::span<const collision::MovingObstacle> moving = {},
                      const geometry::Pose* entry = nullptr);
/// The same on the stretch into the goal.
inline DockStep dock_command(const collision::CollisionWorld& world, const DockPlan& plan,
                             const geometry::Pose& pose, dwa::WheelSpeeds measured,
                             const DockLimits& limits,
                             std::span<const collision::MovingObstacle> moving = {},
                             const geometry::Pose* entry = nullptr) {
  return dock_command(world, plan.inner(), pose, measured, limits, moving, entry);
}

}  // namespace nav::dwa
