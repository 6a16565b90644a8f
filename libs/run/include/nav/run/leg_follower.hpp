#pragma once
// The leg follower: one leg of a mission from wherever the robot is to the leg's goal and its
// final heading. Each cycle it takes the pose estimate and the opponents and returns the wheel
// command the controller chose, a status for the log, and whether the leg is done or failed.
//
// Phases: drive (tangent-graph path with the DWA ranking, or the NF with GDWA/RHC) -> at the
// goal position, slow enough to stop -> final turn (in place, to the goal heading) -> done.
// Inside drive, the ranking policy: DWA along the path to get out of an overlap (recovery),
// near the goal, where the NF cannot lead (blocked cells, stall, an opponent making the path
// go another way than the NF); GDWA/RHC on the NF elsewhere. Re-plans every replan_period_s.
// No allocation and no exceptions per cycle (the waypoint buffer is reserved at construction).

#include <array>
#include <span>
#include <vector>

#include "nav/collision/free_distance.hpp"
#include "nav/dwa/controller.hpp"
#include "nav/dwa/docking.hpp"
#include "nav/dwa/grid_field.hpp"
#include "nav/map/bundle.hpp"
#include "nav/planning/path_planner.hpp"
#include "nav/run/mission.hpp"
#include "nav/run/params.hpp"
#include "nav/run/shapes.hpp"

namespace nav::run {

enum class LegEvent : int {
  driving = 0,    ///< keep going
  reached = 1,    ///< at the goal (and its heading): start the next leg
  timed_out = 2,  ///< the leg took longer than params.time_limit_s
  no_path = 3,    ///< even without opponents no path leads to the goal
};

struct LegInput {
  double t_s = 0.0;
  geometry::Pose pose;        ///< the estimate the controller plans from
  dwa::WheelSpeeds measured;  ///< wheel speeds (predicted over the latency when compensated)
  std::span<const collision::MovingObstacle> moving{};  ///< opponents for the collision check
  std::span<const planning::MovingObstacle> planner_obstacles{};  ///< the same for planning
  /// Tracked robots moving at their estimated velocity (already grown by the margin): the
  /// collision check follows them over each motion (ShapeRuntime::disc_check).
  std::span<const collision::MovingDisc> discs{};
  /// The same tracked robots (those moving) turned round now: each disc at its velocity
  /// reversed for as long as the tracker takes to tell (MovingDisc::moving_for_s), standing
  /// after. Only the drive's collision check sees them: a robot at the end of its way turns
  /// back before the tracker can tell (0.3-0.5 s), and the robot must not be in that way
  /// either. The threat test, the escape manoeuvre and the speed cap keep to the predicted ways.
  std::span<const collision::MovingDisc> turned{};
  /// The safety margin the uncertainty asks for (mm; NaN or less than the base: the base).
  double margin_mm = 0.0;
  /// 1-σ radius of the pose estimate's position (mm; 0: not known). The goal counts as reached
  /// only when the robot is inside the tolerance by 3 σ as well (at least half the tolerance).
  double sigma_mm = 0.0;
};

struct LegStep {
  dwa::WheelSpeeds command{0.0, 0.0};
  const char* status = nullptr;  ///< for the log; null: the supervisor's mode
  LegEvent event = LegEvent::driving;
  /// > 0 on the cycle the leg's first path was planned: its length (the run's shortest).
  double first_path_mm = 0.0;
  char message[200] = {};  ///< timed_out / no_path: one line for the run report
  /// timed_out: the way was blocked at the end (the docking approach, or the turn at the goal
  /// or the pre-dock pose), not just slow.
  bool blocked = false;
};

class LegFollower {
 public:
  /// `controller` and `params` must outlive the follower; `start` is where the robot starts
  /// (the stall watch's first anchor).
  LegFollower(dwa::Controller& controller, const RunParams& params, geometry::Vec2 start);

  /// Starts following `leg` at t_s, with its shape's runtime, its NF (null: none) and its
  /// docking plan (null or Kind::none: none; it must outlive the leg).
  void start(const Leg& leg, ShapeRuntime& shape, const map::NavGrid* grid, double t_s,
             const dwa::DockPlan* dock = nullptr);

  /// One cycle. Never throws, never allocates.
  LegStep step(const LegInput& in);

  /// The path being followed (start first), for the log and the service.
  std::span<const geometry::Vec2> waypoints() const { return waypoints_; }
  /// The length of the way left from `position` (mm): to the waypoint being aimed at and along
  /// the rest of the path (the straight line to the goal before the first plan). No allocation.
  double remaining_mm(geometry::Vec2 position) const;

 private:
  // A docking leg: drive to the pre-dock pose, turn to the goal's heading there, dock along
  // the approach line, and turn the rest of the way at the goal when the heading is still off.
  // A two-stretch approach docks along the outer stretch to the junction, turns there
  // (final_turn, drive_goal_ the junction) and docks along the stretch into the goal.
  enum class Phase { drive, final_turn, dock, done };
  LegStep final_turn(const LegInput& in, LegStep out);
  LegStep dock(const LegInput& in, LegStep out);
  /// The leg is done: reported reached, braking.
  LegStep reached(const LegInput& in, LegStep out) const;
  /// Braking at the acceleration limit along the current arc.
  dwa::WheelSpeeds brake(dwa::WheelSpeeds measured) const;
  /// Docking, and not yet along the approach (driving to, or turning at, the pre-dock pose).
  bool before_dock() const { return dock_ != nullptr && !docked_; }
  LegStep drive(const LegInput& in, double to_goal_mm, LegStep out);
  void plan(const LegInput& in, LegStep& out);
  /// Out of the way of a tracked robot about to run into the robot (one that does not give
  /// way), along the escape manoeuvre: false when none threatens.
  bool evade(const LegInput& in, LegStep& out);
  /// Picks escape_ (kept for a few cycles: re-deciding every cycle dithers).
  void choose_escape(const LegInput& in);
  dwa::ControllerParams& leg_params();
  /// `in` with the standing tracked robots the circumcircle already overlaps as polygons in
  /// `moving` (the exact check) instead of discs; views into this follower's buffers.
  LegInput split_discs(const LegInput& in);
  static constexpr std::size_t kMaxDiscPolygons = 4;
  static constexpr std::size_t kDiscPolygonSides = 16;
  std::array<geometry::Vec2, kMaxDiscPolygons * kDiscPolygonSides> disc_vertices_{};
  std::array<collision::MovingObstacle, kMaxDiscPolygons> disc_obstacles_{};
  std::array<collision::MovingDisc, 8> kept_discs_{};
  /// The drive's collision check: in.discs, then in.turned (as many as fit).
  std::span<const collision::MovingDisc> checked_discs(const LegInput& in);
  std::array<collision::MovingDisc, collision::MovingDiscCheck::kMaxDiscs> checked_discs_{};

  dwa::Controller& controller_;
  const RunParams& params_;
  const Leg* leg_ = nullptr;
  ShapeRuntime* shape_ = nullptr;
  const dwa::DockPlan* dock_ = nullptr;  ///< null: the leg needs no docking
  bool docked_ = false;                  ///< the approach is done (or under way: see Phase::dock)
  /// A two-stretch approach (DockPlan::via): the outer stretch is done, the robot turns at the
  /// junction or is on the stretch into the goal.
  bool via_done_ = false;
  /// The stretch of the approach the robot is on.
  dwa::DockSegment segment() const {
    return dock_->via && !via_done_ ? dock_->outer : dock_->inner();
  }
  bool settling_turn_ = false;  ///< braking a final turn to a stand (see step())
  double dock_blocked_since_s_ = -1.0, dock_backing_until_s_ = -1.0;  ///< see dock()
  double dock_back_to_mm_ = 0.0;  ///< backing out to this far before the goal
  /// Where the drive phase leads and the final turn turns to: the pre-dock pose before docking,
  /// else the goal.
  geometry::Pose drive_goal_;
  const map::NavGrid* grid_ = nullptr;
  dwa::GridField field_;
  std::vector<geometry::Vec2> waypoints_;
  Phase phase_ = Phase::drive;
  std::size_t target_ = 1;
  bool need_plan_ = true, recovering_ = false;
  /// The NF knows only the walls, and only within its corridor round the path planned at the
  /// start. With an opponent the planned path may go another way: longer (round the opponent;
  /// the NF would lead into it) or shorter (the NF, outside its corridor, knows only the way it
  /// was computed along and leads back to it). Then the DWA ranking follows the path: following
  /// the NF there swung the robot between the two ways until the time limit (found by the soak).
  bool nf_other_way_ = false;
  bool first_path_recorded_ = false;
  /// The way the robot came this leg, to back out along (see plan() and retrace()).
  std::array<geometry::Pose, 64> crumbs_{};
  std::size_t crumb_count_ = 0, crumb_next_ = 0, retrace_left_ = 0;
  bool path_found_ = false;  ///< this leg, the planner has found a path
  bool retracing_ = false;
  void drop_crumb(const geometry::Pose& pose);
  const geometry::Pose& newest_crumb() const {
    return crumbs_[(crumb_next_ + crumbs_.size() - 1) % crumbs_.size()];
  }
  LegStep retrace(const LegInput& in, LegStep out);
  /// The docking approach's limits (also backing out along the way the robot came).
  dwa::DockLimits dock_limits() const;
  double last_plan_s_, leg_start_s_ = 0.0;
  // The stall watch: a robot that has not moved 30 mm in 2 s while driving.
  double stall_check_s_ = 0.0, stall_until_s_ = -1.0;
  bool in_stalled_world_ = false;  ///< the last cycle planned with ShapeRuntime::stalled
  double evade_until_s_ = -1.0;    ///< evading (a threat seen) until then
  double escape_chosen_s_ = -1.0;
  dwa::WheelSpeeds escape_;  ///< the wheel speeds the robot evades towards
  geometry::Vec2 stall_anchor_;
};

}  // namespace nav::run
