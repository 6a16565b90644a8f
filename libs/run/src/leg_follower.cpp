#include "nav/run/leg_follower.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>

#include "nav/geometry/kinematics.hpp"
#include "nav/planning/nav_function.hpp"

namespace nav::run {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// The NF's value and the planned path's length agree within this share (plus the slack) when
// they take the same way: the NF's geodesic distance errs by a few per cent, another way round
// an obstacle differs by more.
constexpr double kSameWayRatio = 1.05;
constexpr double kSameWaySlack_mm = 100.0;
// The stall watch: not 30 mm in 2 s while driving -> the DWA ranking along the path for 3 s
// (the NF can hold a polygonal robot in a pocket its circumcircle model does not see).
constexpr double kStallPeriod_s = 2.0, kStallDistance_mm = 30.0, kStallHold_s = 3.0;
// A tracked robot threatens the robot when, kept at its estimated velocity, it comes within
// kThreatGap_mm of the robot's circumcircle (standing where it is) in the next kThreatHorizon_s;
// the robot then takes the motion that stops it farthest from every predicted way.
constexpr double kThreatHorizon_s = 1.5, kThreatStep_s = 0.1, kThreatGap_mm = 60.0;
constexpr double kThreatSpeed_mm_s = 100.0;  // slower: standing, as far as threats go
constexpr double kEvadeHold_s = 0.5;
// Below this speed a threatened robot evades even while it has a path: a robot turning on the
// spot or starting off cannot get out of the way in time on the path's terms (the soak found it
// dithering between turning towards the path and stepping aside until it was hit).
constexpr double kEvadeBelow_mm_s = 200.0;
// The escape manoeuvre: wheel-speed targets on a kManoeuvreGrid x kManoeuvreGrid lattice over
// the speed limits, each wheel reaching its target at the acceleration limit and holding it for
// kEscapeHorizon_s (the robot stands from where its real outline would first touch a wall):
// the one whose least gap to every predicted way is largest, up to kEscapeEnoughGap_mm beyond
// touching (then, among those, the one nearest the current speeds). Chosen again every
// kEscapeRechoose_s. Unlike the cycle's motions, which all brake to a stop within the window,
// these keep going: getting out of a robot's way takes seconds of motion, not one cycle's.
constexpr int kManoeuvreGrid = 9;
constexpr double kEscapeHorizon_s = 3.0, kEscapeStep_s = 0.1;
constexpr double kEscapeEnoughGap_mm = 120.0, kEscapeRechoose_s = 0.2;
// Near a tracked robot the robot drives no faster than it can brake from before the robot,
// coming straight at it at its estimated speed (at least kNearSpeedFloor_mm_s: a standing robot
// may start), closes the gap, with kNearReaction_s for the detector's latency and the cycle:
// the constant-velocity prediction does not see an opponent turn round, this reserve does.
// Never below kNearMinCap_mm_s (the robot must still be able to leave).
constexpr double kNearSpeedFloor_mm_s = 100.0, kNearReaction_s = 0.15, kNearMinCap_mm_s = 150.0;
constexpr double kSettledSpeed_mm_s = 10.0;  // standing, as far as arriving goes
// The way the robot came (LegFollower::crumbs_): a pose every kCrumbEvery_mm of travel. Where the
// tangent graph finds no way out of where the robot is but found one earlier in the leg, the
// robot drives back along it, a crumb at a time (within kCrumbReached_mm of each), planning
// again as it goes.
constexpr double kCrumbEvery_mm = 30.0, kCrumbReached_mm = 5.0;
constexpr double kArriveSigmas = 3.0;
// A standing tracked robot (slower than kThreatSpeed_mm_s) whose disc the robot's circumcircle
// already overlaps goes to the controller as a polygon (exact check) instead of a disc (circle
// test): the circle test refuses every motion then, even moving away, and the robot stood
// for good beside an opponent that waited for it to leave (found by the soak).
constexpr double kDiscAsPolygonSlack_mm = 20.0;
// Docking: the pre-dock pose is reached within this (mm) and turned to within this (rad): the
// approach starts on its line, and a pocket leaves a few mm each side.
constexpr double kPredockTolerance_mm = 10.0;
constexpr double kPredockHeading_rad = 0.5 * std::numbers::pi / 180.0;
// The approach ends this close along its line (mm), standing; or within kDockSettled_mm when
// it has (nearly) stopped (the estimate's noise would keep it correcting otherwise).
constexpr double kDockDone_mm = 2.0, kDockSettled_mm = 5.0, kDockSettledSpeed_mm_s = 3.0;
// Blocked this long on the approach, the robot backs out along it by kDockBackOff_mm (for at
// most kDockBackingFor_s) and tries again.
constexpr double kDockBlockedFor_s = 0.5, kDockBackOff_mm = 60.0, kDockBackingFor_s = 3.0;
// A tracked robot this close (mm, edge to circumcircle) holds the approach.
constexpr double kDockDiscGap_mm = 100.0;

// How close the moving tracked robots' predicted ways come to a point over the threat horizon:
// the least distance between it and a disc's edge.
double closest_approach_mm(std::span<const collision::MovingDisc> discs, geometry::Vec2 at) {
  double least = kInf;
  for (const collision::MovingDisc& d : discs) {
    // A standing robot is a standing obstacle: the ordinary checks keep the robot off it.
    if (geometry::norm(d.velocity_mm_s) < kThreatSpeed_mm_s) continue;
    for (double t = 0.0; t <= kThreatHorizon_s + 1e-9; t += kThreatStep_s) {
      least =
          std::min(least, geometry::distance(d.center_mm + d.velocity_mm_s * t, at) - d.radius_mm);
    }
  }
  return least;
}

// The wheel-speed cap near the tracked robots (above).
double near_speed_cap_mm_s(std::span<const collision::MovingDisc> discs, geometry::Vec2 at,
                           double robot_r_mm, double accel_mm_s2) {
  double cap = kInf;
  for (const collision::MovingDisc& d : discs) {
    const double gap_mm = geometry::distance(d.center_mm, at) - d.radius_mm - robot_r_mm;
    const double closing = std::max(kNearSpeedFloor_mm_s, geometry::norm(d.velocity_mm_s));
    // v^2 / 2a + closing v / a + closing t_r <= gap, for v.
    const double room_mm = gap_mm - closing * kNearReaction_s;
    const double v =
        room_mm > 0.0 ? -closing + std::sqrt(closing * closing + 2.0 * accel_mm_s2 * room_mm) : 0.0;
    cap = std::min(cap, std::max(kNearMinCap_mm_s, v));
  }
  return cap;
}

// The least gap between the robot's circumcircle and the discs' predicted ways while it follows
// a manoeuvre towards `target` wheel speeds from `now` (above).
double manoeuvre_gap_mm(std::span<const collision::MovingDisc> discs,
                        const collision::CollisionWorld& walls, const geometry::Pose& start,
                        dwa::WheelSpeeds now, dwa::WheelSpeeds target,
                        const dwa::RobotLimits& limits) {
  const double robot_r = walls.robot_radius_mm;
  const double dv = limits.wheels.max_accel_mm_s2 * kEscapeStep_s;
  const auto toward = [dv](double v, double goal) { return v + std::clamp(goal - v, -dv, dv); };
  geometry::Pose pose = start;
  dwa::WheelSpeeds v = now;
  bool standing = false;
  double least = kInf;
  for (double t = 0.0; t <= kEscapeHorizon_s + 1e-9; t += kEscapeStep_s) {
    for (const collision::MovingDisc& d : discs) {
      least =
          std::min(least, geometry::distance(d.center_mm + d.velocity_mm_s * t, pose.position()) -
                              d.radius_mm - robot_r);
    }
    if (standing) continue;
    const dwa::WheelSpeeds next{toward(v.left_mm_s, target.left_mm_s),
                                toward(v.right_mm_s, target.right_mm_s)};
    const geometry::Pose moved = geometry::advance_wheels(
        pose, 0.5 * (v.left_mm_s + next.left_mm_s) * kEscapeStep_s,
        0.5 * (v.right_mm_s + next.right_mm_s) * kEscapeStep_s, limits.wheel_base_mm);
    // Into a wall: it stands where it was (the cycle's checks keep it off the wall).
    if (collision::footprint_touches(walls, moved)) {
      standing = true;
      continue;
    }
    pose = moved;
    v = next;
  }
  return least;
}
}  // namespace

LegFollower::LegFollower(dwa::Controller& controller, const RunParams& params, geometry::Vec2 start)
    : controller_(controller), params_(params), last_plan_s_(-kInf), stall_anchor_(start) {
  waypoints_.reserve(4096);
}

void LegFollower::start(const Leg& leg, ShapeRuntime& shape, const map::NavGrid* grid, double t_s,
                        const dwa::DockPlan* dock) {
  leg_ = &leg;
  shape_ = &shape;
  grid_ = grid;
  dock_ = dock != nullptr && dock->needed() ? dock : nullptr;
  docked_ = false;
  via_done_ = false;
  settling_turn_ = false;
  dock_blocked_since_s_ = dock_backing_until_s_ = -kInf;
  in_stalled_world_ = false;
  drive_goal_ = dock_ != nullptr ? dock_->predock : leg.goal;
  phase_ = Phase::drive;
  need_plan_ = true;
  first_path_recorded_ = false;
  path_found_ = retracing_ = false;
  crumb_count_ = crumb_next_ = retrace_left_ = 0;
  leg_start_s_ = t_s;
}

double LegFollower::remaining_mm(geometry::Vec2 position) const {
  if (leg_ == nullptr) return 0.0;
  if (phase_ == Phase::done) return 0.0;
  double mm = 0.0;
  geometry::Vec2 at = position;
  if (phase_ == Phase::drive && waypoints_.size() >= 2 && target_ < waypoints_.size()) {
    for (std::size_t i = target_; i < waypoints_.size(); ++i) {
      mm += geometry::distance(at, waypoints_[i]);
      at = waypoints_[i];
    }
  } else {
    mm += geometry::distance(at, drive_goal_.position());
    at = drive_goal_.position();
  }
  // Docking: the approach from the pre-dock pose to the goal is still to come.
  if (before_dock()) mm += geometry::distance(at, leg_->goal.position());
  return mm;
}

// The ranking policy's starting point each cycle: the run's parameters with the leg's options.
dwa::ControllerParams& LegFollower::leg_params() {
  dwa::ControllerParams& cp = controller_.params();
  cp = params_.controller;
  cp.no_reverse = params_.controller.no_reverse || leg_->no_reverse;
  cp.ranking = leg_->ranking.value_or(params_.controller.ranking);
  return cp;
}

dwa::WheelSpeeds LegFollower::brake(dwa::WheelSpeeds measured) const {
  const dwa::RobotLimits& limits = controller_.limits();
  return dwa::braking_command(measured, limits.wheels.max_accel_mm_s2, limits.cycle_s);
}

LegStep LegFollower::reached(const LegInput& in, LegStep out) const {
  out.event = LegEvent::reached;
  out.command = brake(in.measured);
  out.status = "leg-done";
  return out;
}

LegInput LegFollower::split_discs(const LegInput& in) {
  if (in.discs.empty() || !in.moving.empty()) return in;
  const double robot_r = shape_->exact.robot_radius_mm;
  LegInput out = in;
  std::size_t kept = 0, polygons = 0;
  for (const collision::MovingDisc& d : in.discs) {
    const bool standing_close = geometry::norm(d.velocity_mm_s) < kThreatSpeed_mm_s &&
                                geometry::distance(d.center_mm, in.pose.position()) <
                                    robot_r + d.radius_mm + kDiscAsPolygonSlack_mm;
    if (standing_close && polygons < kMaxDiscPolygons) {
      const std::span<geometry::Vec2> vertices(disc_vertices_.data() + polygons * kDiscPolygonSides,
                                               kDiscPolygonSides);
      geometry::disc_polygon(d.center_mm, d.radius_mm, vertices);
      disc_obstacles_[polygons++] = {vertices};
    } else if (kept < kept_discs_.size()) {
      kept_discs_[kept++] = d;
    }
  }
  out.discs = {kept_discs_.data(), kept};
  out.moving = {disc_obstacles_.data(), polygons};
  return out;
}

std::span<const collision::MovingDisc> LegFollower::checked_discs(const LegInput& in) {
  if (in.turned.empty()) return in.discs;
  std::size_t n = 0;
  for (const std::span<const collision::MovingDisc> part : {in.discs, in.turned}) {
    for (const collision::MovingDisc& d : part) {
      if (n < checked_discs_.size()) checked_discs_[n++] = d;
    }
  }
  return {checked_discs_.data(), n};
}

LegStep LegFollower::retrace(const LegInput& in, LegStep out) {
  // The newest crumb not yet reached: backwards along the line through it at its heading (in
  // reverse where the robot came forward), checked against the walls as a docking approach.
  while (retrace_left_ > 0) {
    if (geometry::distance(in.pose.position(), newest_crumb().position()) > kCrumbReached_mm) {
      break;
    }
    crumb_next_ = (crumb_next_ + crumbs_.size() - 1) % crumbs_.size();
    --crumb_count_;
    --retrace_left_;
  }
  if (retrace_left_ == 0 || crumb_count_ == 0) {
    retracing_ = false;  // back where it started the leg: plan again (no path: no-path)
    path_found_ = false;
    need_plan_ = true;
    out.command = brake(in.measured);
    out.status = "waiting-for-path";
    return out;
  }
  const geometry::Pose& c = newest_crumb();
  const geometry::Vec2 heading{std::cos(c.theta_rad), std::sin(c.theta_rad)};
  const bool came_forward = geometry::dot(in.pose.position() - c.position(), heading) >= 0.0;
  const dwa::DockSegment back{c, came_forward, 0.0,
                              geometry::distance(in.pose.position(), c.position())};
  out.command =
      dwa::dock_command(shape_->dock, back, in.pose, in.measured, dock_limits(), in.moving).command;
  out.status = "backing-out";
  return out;
}

void LegFollower::drop_crumb(const geometry::Pose& pose) {
  if (crumb_count_ > 0 &&
      geometry::distance(pose.position(), newest_crumb().position()) < kCrumbEvery_mm) {
    return;
  }
  crumbs_[crumb_next_] = pose;
  crumb_next_ = (crumb_next_ + 1) % crumbs_.size();
  crumb_count_ = std::min(crumb_count_ + 1, crumbs_.size());
}

LegStep LegFollower::step(const LegInput& in_all) {
  if (!retracing_) drop_crumb(in_all.pose);
  const LegInput in = split_discs(in_all);
  LegStep out;
  const dwa::RobotLimits& limits = controller_.limits();
  // Turning at the pre-dock pose, docking and turning at a docked goal: the docking margin (the
  // plan found those turns free with it, not necessarily with the safety margin).
  const bool docking_world = dock_ != nullptr && phase_ != Phase::drive;
  // The stalled margin is left only once the outline is clear of the full one: back in the full
  // margin while overlapping it, only motions that do not deepen the overlap were left, and a
  // turn that did not deepen it touched with the estimate's heading 1° off (soak seed 3, run
  // 643: the one contact with an obstacle in 3,000 runs).
  const collision::CollisionWorld& world =
      shape_->world_at(in.pose, in.t_s < stall_until_s_ || in_stalled_world_, in.margin_mm);
  in_stalled_world_ = !docking_world && shape_->stalled && &world == &*shape_->stalled;
  controller_.set_world(docking_world ? shape_->dock : world);
  controller_.set_exact_world(&shape_->exact);
  leg_params();
  const double to_goal = geometry::distance(in.pose.position(), drive_goal_.position());
  const double leg_tolerance_mm =
      leg_->tolerance_mm > 0.0 ? leg_->tolerance_mm : params_.goal_tolerance_mm;
  const double time_limit_s = leg_->time_limit_s > 0.0 ? leg_->time_limit_s : params_.time_limit_s;
  const double tolerance_mm =
      before_dock() ? std::min(kPredockTolerance_mm, leg_tolerance_mm) : leg_tolerance_mm;
  const double heading_tolerance_rad =
      before_dock() ? std::min(kPredockHeading_rad, params_.heading_tolerance_rad)
                    : params_.heading_tolerance_rad;

  // At the goal only when also slow enough to stop within the tolerance (latency or a fast
  // approach would carry the robot past it); a turn that drifted off goes back to driving.
  // The braking distance is along the arc the robot is on: both wheels brake together, so it
  // stops when its fastest wheel does, after speed · fastest / (2 a) (speed² / (2 a) straight).
  // Arriving on a sharp arc at 111 mm/s with a wheel at 778 mm/s went 29 mm, not 4: a true
  // final error of 21 mm in the soak (seed 3, run 687) before this took the arc into account.
  const double speed_mm_s = std::abs(dwa::linear_speed_mm_s(in.measured));
  const double fastest_wheel_mm_s =
      std::max(std::abs(in.measured.left_mm_s), std::abs(in.measured.right_mm_s));
  const double brake_product = speed_mm_s * std::max(speed_mm_s, fastest_wheel_mm_s);
  const bool can_stop_here = brake_product <= limits.wheels.max_accel_mm_s2 * tolerance_mm;
  // Where it will stop (a robot still moving brakes a little farther) inside half the
  // tolerance, or inside it and (nearly) standing: stopping as soon as the tolerance was entered
  // left true positions up to 31 mm off in the soak. The estimate's own error counts too: 3 σ
  // of it inside the tolerance (at least half of it), else the true final error reached 22 mm
  // with a 20 mm tolerance.
  const double sigma_mm = std::isfinite(in.sigma_mm) ? in.sigma_mm : 0.0;
  const double settled_within_mm =
      std::max(0.5 * tolerance_mm, tolerance_mm - kArriveSigmas * sigma_mm);
  const double stops_at_mm = to_goal + brake_product / (2.0 * limits.wheels.max_accel_mm_s2);
  const bool arrived = stops_at_mm <= 0.5 * tolerance_mm ||
                       (stops_at_mm <= settled_within_mm && speed_mm_s <= kSettledSpeed_mm_s);
  if (phase_ == Phase::drive && arrived && can_stop_here) {
    phase_ = leg_->final_heading || before_dock() ? Phase::final_turn : Phase::done;
  } else if (phase_ == Phase::final_turn && to_goal > 2.0 * tolerance_mm) {
    phase_ = Phase::drive;
    need_plan_ = true;
  }
  // Facing the goal's heading where the turn will stop (a fast turn brakes past it: the soak
  // of docking goals found 3.7° of overshoot on a 1° tolerance).
  const double turn_rad_s = (in.measured.right_mm_s - in.measured.left_mm_s) / limits.wheel_base_mm;
  const double turn_accel_rad_s2 = 2.0 * limits.wheels.max_accel_mm_s2 / limits.wheel_base_mm;
  const double stops_at_rad =
      in.pose.theta_rad + turn_rad_s * std::abs(turn_rad_s) / (2.0 * turn_accel_rad_s2);
  // Once the turn would stop inside the tolerance it brakes to a stand (latched: with latency
  // the stop lands a little off, and re-deciding each cycle swung the robot round and round in
  // the real-time runs); standing, the heading decides: done, or turn again.
  if (phase_ == Phase::final_turn && !settling_turn_ &&
      std::abs(geometry::wrap_angle(drive_goal_.theta_rad - stops_at_rad)) <=
          heading_tolerance_rad) {
    settling_turn_ = true;
  }
  if (phase_ == Phase::final_turn && settling_turn_) {
    if (fastest_wheel_mm_s > kSettledSpeed_mm_s) {
      out.command = brake(in.measured);
      out.status = "final-turn";
      return out;
    }
    settling_turn_ = false;
    if (std::abs(geometry::wrap_angle(drive_goal_.theta_rad - in.pose.theta_rad)) <=
        heading_tolerance_rad) {
      phase_ = before_dock() ? Phase::dock : Phase::done;
    }
  }
  if (phase_ == Phase::done) return reached(in, out);
  if (in.t_s - leg_start_s_ > time_limit_s) {
    out.event = LegEvent::timed_out;
    const char* why = "";
    if (phase_ == Phase::dock) {
      why = "the docking approach was blocked; ";
    } else if (phase_ == Phase::final_turn) {
      why = via_done_ && !docked_ ? "the turn at the docking junction is blocked; "
            : before_dock()       ? "the turn at the pre-dock pose is blocked; "
                            : "goal position reached but the turn to its heading is blocked; ";
    }
    out.blocked = why[0] != '\0';
    std::snprintf(out.message, sizeof out.message, "%sgoal not reached within %d s", why,
                  static_cast<int>(time_limit_s));
    return out;  // zero, status from the supervisor
  }
  if (phase_ == Phase::dock) return dock(in, out);
  return phase_ == Phase::final_turn ? final_turn(in, out) : drive(in, to_goal, out);
}

dwa::DockLimits LegFollower::dock_limits() const {
  const dwa::RobotLimits& limits = controller_.limits();
  dwa::DockLimits dl;
  dl.speed_mm_s = params_.dock_speed_mm_s;
  dl.accel_mm_s2 = 0.5 * limits.wheels.max_accel_mm_s2;
  dl.wheel_base_mm = limits.wheel_base_mm;
  dl.max_wheel_accel_mm_s2 = limits.wheels.max_accel_mm_s2;
  dl.cycle_s = limits.cycle_s;
  return dl;
}

LegStep LegFollower::dock(const LegInput& in, LegStep out) {
  const dwa::DockLimits dl = dock_limits();
  const dwa::DockSegment segment = this->segment();
  const dwa::DockStep s =
      dwa::dock_command(shape_->dock, segment, in.pose, in.measured, dl, in.moving);
  const double speed_mm_s = std::abs(dwa::linear_speed_mm_s(in.measured));
  const double left_mm = std::abs(s.remaining_mm);
  const bool at_end = (left_mm <= kDockDone_mm && speed_mm_s <= kSettledSpeed_mm_s) ||
                      (left_mm <= kDockSettled_mm && speed_mm_s <= kDockSettledSpeed_mm_s);
  if (at_end && dock_->via && !via_done_) {
    // At the junction: turn on the spot onto the stretch into the goal, then along it.
    via_done_ = true;
    dock_blocked_since_s_ = dock_backing_until_s_ = -kInf;
    drive_goal_ = dwa::approach_pose(dock_->inner(), dock_->approach_mm);
    phase_ = Phase::final_turn;
    return final_turn(in, out);
  }
  if (at_end) {
    docked_ = true;
    drive_goal_ = leg_->goal;
    const bool facing = std::abs(geometry::wrap_angle(leg_->goal.theta_rad - in.pose.theta_rad)) <=
                        params_.heading_tolerance_rad;
    if (facing) {
      phase_ = Phase::done;
      return reached(in, out);
    }
    phase_ = Phase::final_turn;
    return final_turn(in, out);
  }
  // A tracked robot close by: wait for it (the approach is checked against the walls only).
  const double robot_r = shape_->exact.robot_radius_mm;
  for (const collision::MovingDisc& d : in.discs) {
    if (geometry::distance(d.center_mm, in.pose.position()) - d.radius_mm - robot_r <
        kDockDiscGap_mm) {
      out.command = brake(in.measured);
      out.status = "dock-waiting";
      return out;
    }
  }
  // Blocked on the approach (off it near the walls, as the soak found): back out along it,
  // straightening on the way, and try again.
  const double t = in.t_s;
  if (t < dock_backing_until_s_) {
    // No copy of the plan here (it holds a string): the same approach, ended farther out.
    const geometry::Pose back_to = dwa::approach_pose(segment, dock_back_to_mm_);
    const dwa::DockStep b =
        dwa::dock_command(shape_->dock, segment, in.pose, in.measured, dl, in.moving, &back_to);
    if (std::abs(b.remaining_mm) <= kDockSettled_mm && speed_mm_s <= kSettledSpeed_mm_s) {
      dock_backing_until_s_ = -kInf;  // out again: the approach from here
    }
    out.command = b.command;
    out.status = "dock-backing";
    return out;
  }
  if (!s.blocked) {
    dock_blocked_since_s_ = -kInf;
  } else if (!std::isfinite(dock_blocked_since_s_)) {
    dock_blocked_since_s_ = t;
  } else if (t - dock_blocked_since_s_ >= kDockBlockedFor_s) {
    dock_blocked_since_s_ = -kInf;
    dock_backing_until_s_ = t + kDockBackingFor_s;
    dock_back_to_mm_ = std::min(segment.length_mm, std::max(0.0, s.remaining_mm) + kDockBackOff_mm);
  }
  out.command = s.command;
  out.status = s.blocked ? "dock-blocked" : "docking";
  return out;
}

LegStep LegFollower::final_turn(const LegInput& in, LegStep out) {
  dwa::ControllerParams& cp = controller_.params();
  dwa::CycleInput c;
  c.pose = in.pose;
  c.measured = in.measured;
  c.moving = in.moving;
  c.discs = in.discs;
  c.disc_check = in.discs.empty() ? nullptr : shape_->disc_check.get();
  c.target = in.pose.position() + geometry::Vec2{1000.0 * std::cos(drive_goal_.theta_rad),
                                                 1000.0 * std::sin(drive_goal_.theta_rad)};
  cp.ranking = dwa::Ranking::dwa;
  cp.turn_first_threshold_rad = before_dock()
                                    ? std::min(kPredockHeading_rad, params_.heading_tolerance_rad)
                                    : params_.heading_tolerance_rad;
  const dwa::CycleResult r = controller_.cycle(c);
  out.command = r.status == dwa::CycleStatus::turning_in_place ? r.command : brake(in.measured);
  out.status = "final-turn";
  return out;
}

void LegFollower::plan(const LegInput& in, LegStep& out) {
  planning::PathPlanner& planner = *shape_->planner;
  const geometry::Vec2 goal = drive_goal_.position();
  const bool has_opponents = !in.planner_obstacles.empty();
  if (has_opponents) planner.set_moving_obstacles(in.planner_obstacles);
  const planning::PathResult path = planner.plan(in.pose.position(), goal);
  last_plan_s_ = in.t_s;
  need_plan_ = false;
  if (!path) {
    // With an opponent on the table it may be the one in the way (wait for it to move); when
    // even the static obstacles leave no path, say so now rather than at the time limit.
    bool blocked_for_good = !has_opponents;
    if (has_opponents) {
      planner.clear_moving_obstacles();
      blocked_for_good = !planner.plan(in.pose.position(), goal);
    }
    // The polygonal robot went where the circumcircle model has no way out (an evasion carried
    // it between two obstacles closer together than its circumcircle: the docking soak): back
    // the way it came, to where a path existed.
    if (blocked_for_good && path_found_ && crumb_count_ > 0) {
      if (!retracing_) retrace_left_ = crumb_count_;
      retracing_ = true;
      waypoints_.clear();
      return;
    }
    if (blocked_for_good) {
      out.event = LegEvent::no_path;
      std::snprintf(out.message, sizeof out.message,
                    "no path from (%.0f, %.0f) to the goal at (%.0f, %.0f) for shape '%s'",
                    in.pose.x_mm, in.pose.y_mm, goal.x, goal.y, leg_->shape.c_str());
    }
    waypoints_.clear();
    return;
  }
  // Backing out: on until the fulcrum is clear of the expanded obstacles (a path found from
  // inside them may start from the pocket's side and lead back in).
  if (retracing_ && path.start_moved) {
    waypoints_.clear();
    return;
  }
  waypoints_.assign(path.waypoints.begin(), path.waypoints.end());
  target_ = 1;
  path_found_ = true;
  retracing_ = false;
  nf_other_way_ = false;
  if (has_opponents && grid_ != nullptr) {
    const double nf_mm = planning::nav_value(*grid_, in.pose.position());
    nf_other_way_ =
        std::isfinite(nf_mm) && (path.length_mm > kSameWayRatio * nf_mm + kSameWaySlack_mm ||
                                 nf_mm > kSameWayRatio * path.length_mm + kSameWaySlack_mm);
  }
  // Recovery only when the robot outline itself overlaps an obstacle (dead reckoning drifted):
  // near one, the fulcrum inside an expanded polygon is normal for a polygonal robot, and the
  // path's first leg already leads out.
  recovering_ = path.start_moved && collision::footprint_touches(shape_->exact, in.pose);
  if (!first_path_recorded_) {
    out.first_path_mm = path.length_mm;
    first_path_recorded_ = true;
  }
}

LegStep LegFollower::drive(const LegInput& in, double to_goal_mm, LegStep out) {
  const dwa::RobotLimits& limits = controller_.limits();
  dwa::ControllerParams& cp = controller_.params();
  const double t = in.t_s;
  if (params_.global_planning || cp.ranking == dwa::Ranking::gdwa_rhc) {
    if (need_plan_ || t - last_plan_s_ >= params_.replan_period_s) plan(in, out);
  } else {
    waypoints_.assign({in.pose.position(), drive_goal_.position()});
    recovering_ = false;
  }
  if (t - stall_check_s_ >= kStallPeriod_s) {
    if (geometry::distance(in.pose.position(), stall_anchor_) < kStallDistance_mm) {
      stall_until_s_ = t + kStallHold_s;
    }
    stall_anchor_ = in.pose.position();
    stall_check_s_ = t;
  }
  if (out.event == LegEvent::driving && retracing_) return retrace(in, out);
  if (out.event != LegEvent::driving || waypoints_.size() < 2) {
    if (out.event == LegEvent::driving && evade(in, out)) return out;
    out.command = brake(in.measured);
    out.status = "waiting-for-path";
    return out;
  }
  if (recovering_ &&
      geometry::distance(in.pose.position(), waypoints_[1]) <= params_.goal_tolerance_mm) {
    recovering_ = false;  // out: follow the path from here
  }
  if (!recovering_) {
    target_ = planning::next_waypoint(waypoints_, target_, in.pose.position(),
                                      params_.waypoint_switch_mm);
  }
  const double speed_mm_s = std::abs(dwa::linear_speed_mm_s(in.measured));
  if ((speed_mm_s < kEvadeBelow_mm_s || t <= evade_until_s_) && evade(in, out)) return out;
  dwa::CycleInput c;
  c.pose = in.pose;
  c.measured = in.measured;
  c.moving = in.moving;
  c.discs = checked_discs(in);
  c.disc_check = c.discs.empty() ? nullptr : shape_->disc_check.get();
  c.target = waypoints_[target_];
  c.stop_at_target = target_ + 1 == waypoints_.size();
  c.speed_cap_mm_s = near_speed_cap_mm_s(
      in.discs, in.pose.position(), shape_->exact.robot_radius_mm, limits.wheels.max_accel_mm_s2);
  const auto nf_cannot_lead = [&] {
    return to_goal_mm <= params_.final_approach_mm || grid_ == nullptr || t < stall_until_s_ ||
           nf_other_way_ || !std::isfinite(planning::nav_value(*grid_, in.pose.position()));
  };
  if (recovering_ && target_ == 1) {
    // Out of the obstacle first, towards its escape point, by whatever motion does not deepen
    // the overlap (turning on the spot usually does).
    cp.ranking = dwa::Ranking::dwa;
    cp.turn_first_threshold_rad = kInf;
    c.stop_at_target = false;
  } else if (cp.ranking == dwa::Ranking::gdwa_rhc && nf_cannot_lead()) {
    // DWA ranking along the path where the NF cannot lead: its cells are blocked closer to
    // obstacles than the circumcircle clearance (the polygonal robot may go nearer, and the
    // goal itself may lie there), and near the goal the NF is flat.
    cp.ranking = dwa::Ranking::dwa;
  } else if (cp.ranking == dwa::Ranking::gdwa_rhc) {
    field_.grid = grid_;
    c.field = &field_;
  }
  const dwa::CycleResult r = controller_.cycle(c);
  out.command = r.command;
  out.status = dwa::to_string(r.status);
  if (r.status == dwa::CycleStatus::braking_nothing_admissible) evade(in, out);
  return out;
}

void LegFollower::choose_escape(const LegInput& in) {
  const dwa::RobotLimits& limits = controller_.limits();
  const double vmax = limits.wheels.max_speed_mm_s;
  const bool no_reverse = controller_.params().no_reverse;
  double best_gap = -kInf, best_change = kInf;
  escape_ = {0.0, 0.0};
  for (int i = 0; i < kManoeuvreGrid; ++i) {
    for (int j = 0; j < kManoeuvreGrid; ++j) {
      const dwa::WheelSpeeds target{-vmax + 2.0 * vmax * i / (kManoeuvreGrid - 1),
                                    -vmax + 2.0 * vmax * j / (kManoeuvreGrid - 1)};
      if (no_reverse && target.left_mm_s + target.right_mm_s < 0.0) continue;
      const double gap =
          std::min(kEscapeEnoughGap_mm,
                   manoeuvre_gap_mm(in.discs, shape_->exact, in.pose, in.measured, target, limits));
      const double change = std::hypot(target.left_mm_s - in.measured.left_mm_s,
                                       target.right_mm_s - in.measured.right_mm_s);
      if (gap > best_gap + 1.0 || (gap >= best_gap - 1.0 && change < best_change)) {
        best_gap = gap;
        best_change = change;
        escape_ = target;
      }
    }
  }
  escape_chosen_s_ = in.t_s;
}

bool LegFollower::evade(const LegInput& in, LegStep& out) {
  // Only a tracked robot about to run into where the robot is (one that does not give way)
  // and only when nothing else is left: waiting for a path, no admissible motion, or too slow
  // to get out of the way on the path's terms.
  if (in.discs.empty()) return false;
  if (closest_approach_mm(in.discs, in.pose.position()) <
      shape_->exact.robot_radius_mm + kThreatGap_mm) {
    if (in.t_s > evade_until_s_) escape_chosen_s_ = -kInf;  // a new threat: a new escape
    evade_until_s_ = in.t_s + kEvadeHold_s;
  }
  // Held a little after the threat passed: braking along an evasive arc (what waiting does) is
  // checked against nothing.
  if (in.t_s > evade_until_s_) return false;
  if (in.t_s - escape_chosen_s_ >= kEscapeRechoose_s) choose_escape(in);
  dwa::CycleInput c;
  c.pose = in.pose;
  c.measured = in.measured;
  c.moving = in.moving;
  c.discs = in.discs;
  c.disc_check = shape_->disc_check.get();
  // The cycle checks its motions against the walls and the discs; where it steers does not
  // matter here.
  c.target = in.pose.position() +
             geometry::Vec2{std::cos(in.pose.theta_rad), std::sin(in.pose.theta_rad)} * 1000.0;
  dwa::ControllerParams& cp = controller_.params();
  cp.ranking = dwa::Ranking::dwa;
  cp.turn_first_threshold_rad = kInf;  // no time to face the way out first
  controller_.cycle(c);
  // Of the admissible motions the one nearest the manoeuvre's wheel speeds (the window's
  // corner towards them, usually); when the discs leave none admissible, of those only the
  // discs refused: an opponent that does not give way is coming anyway.
  bool any_admissible = false;
  for (const dwa::Sample& x : controller_.samples()) any_admissible |= x.admissible;
  double best = kInf;
  out.command = brake(in.measured);
  for (const dwa::Sample& x : controller_.samples()) {
    if (any_admissible ? !x.admissible : !x.disc_blocked) continue;
    const double off = std::hypot(x.speeds.left_mm_s - escape_.left_mm_s,
                                  x.speeds.right_mm_s - escape_.right_mm_s);
    if (off < best) {
      best = off;
      out.command = x.speeds;
    }
  }
  out.status = "evading";
  return true;
}

}  // namespace nav::run
