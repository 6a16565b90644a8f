#include "nav/dwa/docking.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "nav/collision/motion.hpp"
#include "nav/geometry/kinematics.hpp"

namespace nav::dwa {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
// The line-following law: the speed along the line is at most kAlongGain_per_s × the distance
// left (and what braking at DockLimits::accel_mm_s2 allows); the heading steers back onto the
// line by atan(lateral / kLateralScale_mm), at most kMaxSteer_rad, turned at kHeadingGain_per_s.
// An 8 mm offset is corrected within about 100 mm of the approach (tests/unit/test_run.cpp).
constexpr double kAlongGain_per_s = 2.0;
constexpr double kLateralScale_mm = 30.0;
constexpr double kMaxSteer_rad = 0.25;
constexpr double kSteerFade_mm = 40.0;
constexpr double kHeadingGain_per_s = 3.0;
constexpr double kMaxTurnWheel_mm_s = 80.0;  // the share of a wheel's speed that turns
constexpr double kCheckSlack_mm = 2.0;

std::string obstacle_name(const collision::CollisionResult& r,
                          std::span<const map::ObstacleGeometry> obstacles) {
  const int i = r.contact.obstacle;
  if (i >= 0 && static_cast<std::size_t>(i) < obstacles.size()) {
    return "'" + obstacles[static_cast<std::size_t>(i)].name + "'";
  }
  return i >= 0 ? "#" + std::to_string(i) : "an obstacle";
}

// The approach of one direction and curvature: the free stretch of it out of the goal, then
// the nearest pre-dock point on it where the robot turns freely.
struct Approach {
  bool found = false;
  geometry::Pose predock;
  double approach_mm = 0.0;
  double curvature_per_mm = 0.0;
  std::string why;  ///< when not found
};

// Travelling forward into the goal, the robot comes along the motion out of the goal backwards
// (and forwards for a reverse approach): the same swept area either way.
collision::Motion out_of_goal(const geometry::Pose& goal, bool reverse, double curvature) {
  return collision::arc_motion(goal, curvature, /*backward=*/!reverse);
}

// `world` checks the approach, `turn_world` the turn at the pre-dock pose: the controller's
// (the safety margin), since the robot arrives there only within its tolerance.
Approach search(const collision::CollisionWorld& world, const collision::CollisionWorld& turn_world,
                const geometry::Pose& goal, bool reverse, double curvature,
                std::span<const map::ObstacleGeometry> names) {
  Approach a;
  a.curvature_per_mm = curvature;
  const char* way = reverse ? "in reverse" : "forward";
  const collision::Motion out = out_of_goal(goal, reverse, curvature);
  // A gentle arc is searched over a quarter turn at most (longer, it leaves the goal's side).
  const double longest =
      curvature == 0.0 ? kMaxApproach_mm
                       : std::min(kMaxApproach_mm, 0.5 * std::numbers::pi / std::abs(curvature));
  const collision::CollisionResult r = free_distance_along(world, out, longest);
  if (r.status == collision::CollisionStatus::already_overlapping || r.start_overlap) {
    a.why = std::string(way) + ": the outline at the goal overlaps " + obstacle_name(r, names);
    return a;
  }
  const double free_mm = r.status == collision::CollisionStatus::free ? longest : r.progress;
  for (double s = kApproachStep_mm; s <= free_mm; s += kApproachStep_mm) {
    if (!turns_freely(turn_world, collision::pose_after(out, s).position())) continue;
    double chosen = s;  // some room beyond the first free point, where there is any
    for (double more = kPredockSlack_mm; more > 0.0; more -= kApproachStep_mm) {
      if (s + more <= free_mm &&
          turns_freely(turn_world, collision::pose_after(out, s + more).position())) {
        chosen = s + more;
        break;
      }
    }
    a.found = true;
    a.predock = collision::pose_after(out, chosen);
    a.approach_mm = chosen;
    return a;
  }
  char b[200];
  if (r.status == collision::CollisionStatus::free) {
    std::snprintf(b, sizeof b, "%s: no point within %.0f mm of the goal where it can turn", way,
                  longest);
  } else {
    std::snprintf(b, sizeof b, "%s: free for only %.0f mm (then %s) and it cannot turn there", way,
                  free_mm, obstacle_name(r, names).c_str());
  }
  a.why = b;
  return a;
}

// Whether a turn on the spot by `angle_rad` from `pose` is free there and a few mm off it
// either way: the robot ends an approach only within kDockSettled (5 mm) of its end, and a turn
// planned free at the exact point was blocked 1.5 mm from it (found by the docking soak).
bool turn_free_nearby(const collision::CollisionWorld& world, const geometry::Pose& pose,
                      bool counter_clockwise, double angle_rad) {
  constexpr double kTurnSlack_mm = 3.0;
  constexpr geometry::Vec2 kOffsets[] = {{0.0, 0.0},
                                         {kTurnSlack_mm, 0.0},
                                         {-kTurnSlack_mm, 0.0},
                                         {0.0, kTurnSlack_mm},
                                         {0.0, -kTurnSlack_mm}};
  for (const geometry::Vec2 off : kOffsets) {
    const geometry::Pose at{pose.x_mm + off.x, pose.y_mm + off.y, pose.theta_rad};
    const collision::CollisionResult turn = free_distance_along(
        world, collision::turn_in_place_motion(at, counter_clockwise), angle_rad);
    if (turn.status != collision::CollisionStatus::free || turn.start_overlap) return false;
  }
  return true;
}

// Whether the robot can stand at `turned` (its heading `turned_by_rad` off the one it needs) and
// turn back by -turned_by_rad, the short way, as the controller's turn on the spot does.
bool turns_back_free(const collision::CollisionWorld& world, const geometry::Pose& turned,
                     double turned_by_rad) {
  return !collision::footprint_touches(world, turned) &&
         turn_free_nearby(world, turned, turned_by_rad < 0.0, std::abs(turned_by_rad));
}

// Every single-stretch approach searched: forward, then in reverse (when allowed), straight and
// each arc either way; f(reverse, curvature_per_mm).
template <class F>
void for_each_approach(bool allow_reverse, F&& f) {
  for (const bool reverse : {false, true}) {
    if (reverse && !allow_reverse) break;
    for (const double k : kApproachCurvatures_per_mm) {
      for (const double curvature : {k, -k}) {
        if (k == 0.0 && curvature < 0.0) continue;  // -0: the same line
        f(reverse, curvature);
      }
    }
  }
}

// Between approaches about as long, the pre-dock pose nearer to where the robot comes from: up
// to this much added (mm) for one 3 m away.
constexpr double kAsLong_mm = 50.0;
double far_cost_mm(geometry::Vec2 predock, geometry::Vec2 from) {
  return kAsLong_mm * std::min(1.0, geometry::distance(predock, from) / 3000.0);
}

// Two stretches (DockPlan::via): a stretch into the goal at its heading, free for a little,
// with a junction on it where the robot turns on the spot by part of a turn onto a second
// stretch that leads out to a pre-dock pose; per direction and curvature of the stretch into the
// goal, the junction nearest the goal and the smallest turn there that has one, of those the
// shortest in all.
bool plan_via(const collision::CollisionWorld& controller_world,
              const collision::CollisionWorld& dock_world, const geometry::Pose& goal,
              geometry::Vec2 from, bool allow_reverse, std::span<const map::ObstacleGeometry> names,
              const std::function<bool(geometry::Vec2)>& reachable, DockPlan& plan,
              int& unreachable) {
  constexpr double kTurnCost_mm_per_rad = 100.0;  // a turn on the spot costs time, as a detour
  constexpr double kInnerCurvatures_per_mm[] = {0.0, 1.0 / 1000.0, -1.0 / 1000.0, 1.0 / 400.0,
                                                -1.0 / 400.0};
  bool found = false;
  double best_cost = 0.0;
  for (const bool reverse1 : {false, true}) {
    if (reverse1 && !allow_reverse) break;
    for (const double k1 : kInnerCurvatures_per_mm) {
      const collision::Motion out1 = out_of_goal(goal, reverse1, k1);
      const double longest = k1 == 0.0
                                 ? kMaxJunction_mm
                                 : std::min(kMaxJunction_mm, 0.5 * std::numbers::pi / std::abs(k1));
      const collision::CollisionResult r = free_distance_along(dock_world, out1, longest);
      if (r.status == collision::CollisionStatus::already_overlapping || r.start_overlap) continue;
      const double free_mm = r.status == collision::CollisionStatus::free ? longest : r.progress;
      bool here = false;  // a second stretch from this junction: no farther ones
      for (double s = kJunctionStep_mm; s <= free_mm && !here; s += kJunctionStep_mm) {
        const geometry::Pose j = collision::pose_after(out1, s);
        for (const double turn_deg : kJunctionTurns_deg) {
          for (const double sign : {1.0, -1.0}) {
            const double d_rad = sign * turn_deg * std::numbers::pi / 180.0;
            // At the junction the robot turns from jh back to j's heading.
            const geometry::Pose jh{j.x_mm, j.y_mm, geometry::wrap_angle(j.theta_rad + d_rad)};
            if (!turns_back_free(dock_world, jh, d_rad)) continue;
            for_each_approach(allow_reverse, [&](bool reverse2, double k2) {
              const Approach a = search(dock_world, controller_world, jh, reverse2, k2, names);
              if (!a.found) return;
              if (reachable && !reachable(a.predock.position())) {
                ++unreachable;
                return;
              }
              here = true;
              const double cost = s + a.approach_mm + kTurnCost_mm_per_rad * std::abs(d_rad) +
                                  far_cost_mm(a.predock.position(), from);
              if (found && cost >= best_cost - 1e-9) return;
              found = true;
              best_cost = cost;
              plan.kind = reverse1 ? DockPlan::Kind::reverse : DockPlan::Kind::forward;
              plan.entry = goal;
              plan.curvature_per_mm = k1;
              plan.approach_mm = s;
              plan.via = true;
              plan.outer = {jh, reverse2, k2, a.approach_mm};
              plan.predock = a.predock;
            });
          }
          if (here) break;  // the smallest turn at this junction that leads out
        }
      }
    }
  }
  return found;
}
}  // namespace

bool turns_freely(const collision::CollisionWorld& world, geometry::Vec2 at) {
  const collision::CollisionResult r =
      free_distance_along(world, collision::turn_in_place_motion({at.x, at.y, 0.0}, true), kTwoPi);
  return r.status == collision::CollisionStatus::free && !r.start_overlap;
}

std::vector<collision::CollisionWorld> roomier_dock_worlds(const map::Bundle& bundle,
                                                           const std::string& shape,
                                                           double dock_margin_mm) {
  std::vector<collision::CollisionWorld> worlds;
  for (const double m : kRoomierDockMargins_mm) {
    if (m > dock_margin_mm) worlds.push_back(collision::make_collision_world(bundle, shape, m));
  }
  return worlds;
}

DockPlan plan_dock_with_room(const collision::CollisionWorld& controller_world,
                             std::span<const collision::CollisionWorld> roomier,
                             const collision::CollisionWorld& dock_world,
                             const geometry::Pose& goal, geometry::Vec2 from, bool allow_reverse,
                             std::span<const map::ObstacleGeometry> obstacle_names,
                             const std::function<bool(geometry::Vec2)>& reachable) {
  // An approach planned with the docking margin alone ran along a table edge 3 mm off it where
  // a wider one kept 8 mm (the noisy robot's estimate is a few mm off on the way in).
  for (const collision::CollisionWorld& w : roomier) {
    DockPlan plan =
        plan_dock(controller_world, w, goal, from, allow_reverse, obstacle_names, reachable);
    if (plan.kind != DockPlan::Kind::impossible) return plan;
  }
  return plan_dock(controller_world, dock_world, goal, from, allow_reverse, obstacle_names,
                   reachable);
}

DockPlan plan_dock(const collision::CollisionWorld& controller_world,
                   const collision::CollisionWorld& dock_world, const geometry::Pose& goal,
                   geometry::Vec2 from, bool allow_reverse,
                   std::span<const map::ObstacleGeometry> obstacle_names,
                   const std::function<bool(geometry::Vec2)>& reachable) {
  DockPlan plan;
  // None needed where it turns freely, also a few mm off the goal (where it stops): a goal with
  // less to spare stopped 0.3 mm beyond and could not turn (the docking soak).
  if (turn_free_nearby(controller_world, {goal.x_mm, goal.y_mm, 0.0}, true, kTwoPi)) return plan;
  if (collision::footprint_touches(dock_world, goal)) {
    // Which obstacle: the straight motion out of the goal names what it starts in.
    const collision::CollisionResult r =
        free_distance_along(dock_world, out_of_goal(goal, false, 0.0), kApproachStep_mm);
    plan.kind = DockPlan::Kind::impossible;
    plan.reason = "the outline at the goal overlaps " + obstacle_name(r, obstacle_names);
    return plan;
  }
  std::string why_forward, why_reverse;
  bool found = false;
  int unreachable = 0;
  double best_cost = 0.0;
  // Arriving at the goal's heading first; where no approach does, at a heading up to 180° off
  // it, then turning on the spot the rest of the way (where that turn is free): the nearest
  // such heading that has an approach.
  for (const double offset_deg : kArrivalOffsets_deg) {
    for (const double sign : {1.0, -1.0}) {
      if (offset_deg == 0.0 && sign < 0.0) continue;
      const double offset_rad = sign * offset_deg * std::numbers::pi / 180.0;
      const geometry::Pose entry{goal.x_mm, goal.y_mm,
                                 geometry::wrap_angle(goal.theta_rad + offset_rad)};
      // From the entry heading back to the goal's: turning by -offset.
      if (offset_deg != 0.0 && !turns_back_free(dock_world, entry, offset_rad)) continue;
      for_each_approach(allow_reverse, [&](bool reverse, double curvature) {
        // The straight approach's reason is the telling one (arcs fail the same way).
        const bool telling = curvature == 0.0 && offset_deg == 0.0;
        const Approach a =
            search(dock_world, controller_world, entry, reverse, curvature, obstacle_names);
        if (!a.found) {
          if (telling) (reverse ? why_reverse : why_forward) = a.why;
          return;
        }
        if (reachable && !reachable(a.predock.position())) {
          if (telling) {
            (reverse ? why_reverse : why_forward) =
                std::string(reverse ? "in reverse" : "forward") +
                ": no path leads to where it would start";
          }
          ++unreachable;
          return;
        }
        // Shorter first; between about as long, the pre-dock pose nearer to where it comes from.
        const double cost = a.approach_mm + far_cost_mm(a.predock.position(), from);
        if (!found || cost < best_cost - 1e-9) {
          found = true;
          best_cost = cost;
          plan.kind = reverse ? DockPlan::Kind::reverse : DockPlan::Kind::forward;
          plan.entry = entry;
          plan.predock = a.predock;
          plan.approach_mm = a.approach_mm;
          plan.curvature_per_mm = a.curvature_per_mm;
        }
      });
    }
    if (found) break;  // the least offset that has an approach
  }
  if (!found) {
    found = plan_via(controller_world, dock_world, goal, from, allow_reverse, obstacle_names,
                     reachable, plan, unreachable);
  }
  if (!found) {
    plan.kind = DockPlan::Kind::impossible;
    plan.reason =
        "no approach into the goal, straight or along an arc of radius >= 300 mm, at its heading "
        "or at one it can turn from to it, nor with a turn on the spot on the way in (" +
        why_forward +
        (allow_reverse ? "; " + why_reverse : std::string("; reversing not allowed")) +
        (unreachable > 0
             ? "; " + std::to_string(unreachable) + " approaches start where no path leads"
             : std::string()) +
        ")";
  }
  return plan;
}

geometry::Pose approach_pose(const DockSegment& segment, double s_mm) {
  return collision::pose_after(
      out_of_goal(segment.entry, segment.reverse, segment.curvature_per_mm), s_mm);
}

DockStep dock_command(const collision::CollisionWorld& world, const DockSegment& segment,
                      const geometry::Pose& pose, dwa::WheelSpeeds measured,
                      const DockLimits& limits, std::span<const collision::MovingObstacle> moving,
                      const geometry::Pose* entry) {
  DockStep out;
  const geometry::Pose& goal = entry != nullptr ? *entry : segment.entry;
  const double travel_sign = segment.reverse ? -1.0 : 1.0;  // the fulcrum's, into the goal
  const double k = segment.curvature_per_mm;
  // Where on the approach the robot is: the distance left to the goal, the offset (left of the
  // travel direction > 0) and the approach's heading there.
  double ref_heading = goal.theta_rad;
  if (k == 0.0) {
    const geometry::Vec2 d =
        geometry::Vec2{std::cos(goal.theta_rad), std::sin(goal.theta_rad)} * travel_sign;
    const geometry::Vec2 off = pose.position() - goal.position();
    out.remaining_mm = -geometry::dot(off, d);
    out.lateral_mm = geometry::cross(d, off);
  } else {
    // On a circle the heading is the radius' direction plus a quarter turn (towards the centre
    // on the left for k > 0); along the approach it changes by -k * travel_sign per mm before
    // the goal.
    const geometry::Vec2 centre =
        goal.position() + geometry::Vec2{-std::sin(goal.theta_rad), std::cos(goal.theta_rad)} / k;
    const geometry::Vec2 v = pose.position() - centre;
    const double quarter = std::copysign(0.5 * std::numbers::pi, k);
    ref_heading = std::atan2(v.y, v.x) + quarter;
    out.remaining_mm = geometry::wrap_angle(goal.theta_rad - ref_heading) / (k * travel_sign);
    out.lateral_mm = travel_sign * std::copysign(1.0, k) * (1.0 / std::abs(k) - geometry::norm(v));
  }
  // Along the approach: towards the goal, braking to stop there (back when past it).
  const double left = std::abs(out.remaining_mm);
  const double along =
      std::copysign(std::min({limits.speed_mm_s, std::sqrt(2.0 * limits.accel_mm_s2 * left),
                              kAlongGain_per_s * left}),
                    out.remaining_mm);
  const double forward_mm_s = travel_sign * along;  // the fulcrum's speed, robot frame
  // Heading: the approach's, tilted to steer back onto it in the direction it moves, plus the
  // arc's own turn rate.
  // Fading out over the last kSteerFade_mm: at the goal its heading counts, not the last mm of
  // offset.
  const double steer =
      std::clamp(std::atan(out.lateral_mm / kLateralScale_mm), -kMaxSteer_rad, kMaxSteer_rad) *
      std::min(1.0, std::abs(out.remaining_mm) / kSteerFade_mm);
  const double moving_sign = along > 0.0 ? 1.0 : (along < 0.0 ? -1.0 : 0.0);
  const double want = ref_heading - moving_sign * steer;
  const double half_base = 0.5 * limits.wheel_base_mm;
  const double turn_wheel =
      std::clamp(kHeadingGain_per_s * geometry::wrap_angle(want - pose.theta_rad) * half_base,
                 -kMaxTurnWheel_mm_s, kMaxTurnWheel_mm_s) +
      k * forward_mm_s * half_base;
  const dwa::WheelSpeeds want_speeds{forward_mm_s - turn_wheel, forward_mm_s + turn_wheel};
  const double dv = limits.max_wheel_accel_mm_s2 * limits.cycle_s;
  out.command = {
      measured.left_mm_s + std::clamp(want_speeds.left_mm_s - measured.left_mm_s, -dv, dv),
      measured.right_mm_s + std::clamp(want_speeds.right_mm_s - measured.right_mm_s, -dv, dv)};
  // The motion it commands, for a cycle and its stopping distance: free of the walls?
  const collision::Motion m = collision::motion_from_wheel_speeds(
      pose, out.command.left_mm_s, out.command.right_mm_s, limits.wheel_base_mm);
  if (m.kind == collision::Motion::Kind::stationary) return out;
  const double speed = collision::progress_per_s(out.command.left_mm_s, out.command.right_mm_s,
                                                 limits.wheel_base_mm);
  double need = speed * limits.cycle_s;
  if (m.kind == collision::Motion::Kind::turn_in_place) {
    need += 0.01;  // rad
  } else {
    need += speed * speed / (2.0 * limits.max_wheel_accel_mm_s2) + kCheckSlack_mm;
  }
  collision::QueryOptions q;
  q.moving = moving;
  const collision::CollisionResult r = free_distance_along(world, m, need, q);
  if (r.status != collision::CollisionStatus::free) {
    out.blocked = true;
    out.command = dwa::braking_command(measured, limits.max_wheel_accel_mm_s2, limits.cycle_s);
  }
  return out;
}

}  // namespace nav::dwa
