#include "nav/run/runner.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <ostream>
#include <vector>

#include "nav/collision/free_distance.hpp"
#include "nav/collision/world.hpp"
#include "nav/dwa/controller.hpp"
#include "nav/geometry/expansion.hpp"
#include "nav/planning/artefacts.hpp"
#include "nav/planning/nav_function.hpp"
#include "nav/planning/path_planner.hpp"
#include "nav/run/odometry.hpp"

namespace nav::run {

const char* to_string(RunOutcome outcome) {
  switch (outcome) {
    case RunOutcome::reached:
      return "reached";
    case RunOutcome::timed_out:
      return "timed-out";
    case RunOutcome::no_path:
      return "no-path";
    case RunOutcome::collision:
      return "collision";
    case RunOutcome::drive_fault:
      return "drive-fault";
    case RunOutcome::interrupted:
      return "interrupted";
  }
  return "?";
}

const char* log_header() {
  return "t_s,x_mm,y_mm,theta_rad,v_left_mm_s,v_right_mm_s,cmd_left_mm_s,cmd_right_mm_s,shape,"
         "est_x_mm,est_y_mm,est_theta_rad,status,leg,opp_x_mm,opp_y_mm,cycle_ms";
}

namespace {

using geometry::Pose;
using geometry::Vec2;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kOpponentSides = 16;
// The NF's value and the planned path's length agree within this share (plus the slack) when
// they take the same way: the NF's geodesic distance errs by a few per cent, another way round
// an obstacle differs by more.
constexpr double kSameWayRatio = 1.05;
constexpr double kSameWaySlack_mm = 100.0;

// The NF grid as the controller's navigation function (bilinear reads).
struct GridField final : dwa::NavigationField {
  const map::NavGrid* grid = nullptr;
  double value_mm(Vec2 p) const override { return planning::nav_value(*grid, p); }
  double resolution_mm() const override { return grid->resolution_mm; }
};

// The safety margin is a buffer against what the controller does not model (slip, latency).
// Once that has eaten into it, the grown outline overlaps an obstacle and only motions that do
// not deepen the overlap stay admissible; wedged between two obstacles nothing useful is left
// and the robot freezes (found by the soak). A robot that stalls so plans with this share of the
// margin for the stall watch's few seconds.
constexpr double kStalledMarginShare = 0.5;

// Everything the loop needs for one robot shape, built at set-up.
struct ShapeRuntime {
  collision::CollisionWorld world;  ///< the controller's: outline grown by the safety margin
  /// Outline grown by kStalledMarginShare of the margin (when the margin is > 0).
  std::optional<collision::CollisionWorld> stalled;
  collision::CollisionWorld exact;  ///< the real outline (true-pose clearance in simulation)

  /// The world to plan with at `pose`: the margin's unless the robot stalled with the grown
  /// outline overlapping an obstacle there.
  const collision::CollisionWorld& world_at(const Pose& pose, bool stalled_now) const {
    if (!stalled_now || !stalled || !collision::footprint_touches(world, pose)) return world;
    return *stalled;
  }
  planning::TangentGraph graph;
  std::unique_ptr<planning::PathPlanner> planner;
  double radius_mm = 0.0;
};

double segment_distance(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  // Segments that cross are at distance 0; otherwise the nearest pair involves an endpoint.
  const double d1 = geometry::orient(a, b, c), d2 = geometry::orient(a, b, d);
  const double d3 = geometry::orient(c, d, a), d4 = geometry::orient(c, d, b);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) {
    return 0.0;
  }
  return std::min({geometry::distance_to_segment(a, c, d), geometry::distance_to_segment(b, c, d),
                   geometry::distance_to_segment(c, a, b), geometry::distance_to_segment(d, a, b)});
}

// Distance between the true robot polygon and the nearest obstacle piece or opponent (0 when
// they touch or overlap). Simulation bookkeeping, not the controller's collision code.
double true_clearance(const collision::CollisionWorld& w, const Pose& pose,
                      std::span<const Vec2> opponent) {
  Vec2 robot[collision::max_robot_vertices];
  const std::size_t n = w.robot.size();
  geometry::Box box;
  for (std::size_t i = 0; i < n; ++i) {
    robot[i] = geometry::to_world(pose, w.robot[i]);
    box.add(robot[i]);
  }
  const std::span<const Vec2> r(robot, n);
  const auto polygon_distance = [&](std::span<const Vec2> o) {
    double best = kInf;
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < o.size(); ++j) {
        best = std::min(best, segment_distance(r[i], r[(i + 1) % n], o[j], o[(j + 1) % o.size()]));
      }
    }
    // Containment without edge contact: one polygon inside the other.
    if (geometry::locate(o, r[0]) != geometry::Side::outside ||
        geometry::locate(r, o[0]) != geometry::Side::outside) {
      return 0.0;
    }
    return best;
  };
  double best = kInf;
  const geometry::Box near = box.inflated(300.0);
  for (const collision::WorldPiece& p : w.pieces) {
    const std::span<const Vec2> o(w.vertices.data() + p.first, p.count);
    if (!near.intersects(geometry::bounding_box(o))) continue;
    best = std::min(best, polygon_distance(o));
  }
  if (!opponent.empty()) best = std::min(best, polygon_distance(opponent));
  return best;
}

// Regular polygon circumscribing a disc (opponents for the collision check).
void disc_polygon(Vec2 c, double radius_mm, std::array<Vec2, kOpponentSides>& out) {
  const double rv = radius_mm / std::cos(std::numbers::pi / kOpponentSides);
  for (int i = 0; i < kOpponentSides; ++i) {
    const double a = 2.0 * std::numbers::pi * i / kOpponentSides;
    out[static_cast<std::size_t>(i)] = {c.x + rv * std::cos(a), c.y + rv * std::sin(a)};
  }
}

double wrap(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

// Dead reckoning forward over the commands in flight: each holds for one cycle, the wheels
// follow it no faster than the acceleration limit.
void predict(Pose& pose, dwa::WheelSpeeds& speeds, const std::array<dwa::WheelSpeeds, 16>& queue,
             std::size_t count, const dwa::RobotLimits& limits, double cycle_s) {
  constexpr int kSteps = 4;
  const double h = cycle_s / kSteps;
  const double dv = limits.wheels.max_accel_mm_s2 * h;
  for (std::size_t i = 0; i < count; ++i) {
    for (int k = 0; k < kSteps; ++k) {
      const double l0 = speeds.left_mm_s, r0 = speeds.right_mm_s;
      speeds.left_mm_s = std::clamp(queue[i].left_mm_s, l0 - dv, l0 + dv);
      speeds.right_mm_s = std::clamp(queue[i].right_mm_s, r0 - dv, r0 + dv);
      const double dl = 0.5 * (l0 + speeds.left_mm_s) * h, dr = 0.5 * (r0 + speeds.right_mm_s) * h;
      const double ds = 0.5 * (dl + dr), dth = (dr - dl) / limits.wheel_base_mm;
      const double mid = pose.theta_rad + 0.5 * dth;
      pose.x_mm += ds * std::cos(mid);
      pose.y_mm += ds * std::sin(mid);
      pose.theta_rad = wrap(pose.theta_rad + dth);
    }
  }
}

// CPU time of this thread: what one cycle costs, whatever else the machine runs.
double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

// The robot outline moved outwards by margin_mm (each edge offset, neighbours meeting at the
// intersection of their offset lines): the controller plans with it, so the small differences
// between the commanded arc and what the wheels really do (they accelerate within the cycle,
// they slip) do not bring the real outline into contact.
geometry::Polygon offset_polygon(const geometry::Polygon& p, double margin_mm) {
  const std::size_t n = p.size();
  geometry::Polygon out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = p[(i + n - 1) % n], b = p[i], c = p[(i + 1) % n];
    const Vec2 u = (b - a) / geometry::norm(b - a), w = (c - b) / geometry::norm(c - b);
    const Vec2 nu{u.y, -u.x}, nw{w.y, -w.x};  // outward normals of a ccw polygon
    const double denom = 1.0 + geometry::dot(nu, nw);
    out[i] = denom > 1e-9 ? b + (nu + nw) * (margin_mm / denom) : b + nu * margin_mm;
  }
  return out;
}

collision::CollisionWorld margin_world(const map::Bundle& bundle, const std::string& shape,
                                       double margin_mm) {
  if (margin_mm <= 0) return collision::make_collision_world(bundle, shape);
  const map::RobotShape* robot_shape = bundle.map.robot.find_shape(shape);
  const geometry::Polygon robot = offset_polygon(robot_shape->polygon, margin_mm);
  const double radius = geometry::expansion_radius(robot);
  std::vector<map::ExpandedPieceRef> pieces;
  for (std::size_t o = 0; o < bundle.obstacles.size(); ++o) {
    for (std::size_t k = 0; k < bundle.obstacles[o].pieces.size(); ++k) {
      pieces.push_back({static_cast<int>(o), static_cast<int>(k),
                        geometry::expand(bundle.obstacles[o].pieces[k], radius,
                                         bundle.parameters.max_overshoot_mm)});
    }
  }
  return collision::make_collision_world(robot, pieces, shape);
}

}  // namespace

RunReport run_mission(const RunSetup& setup) {
  const map::Bundle& bundle = *setup.bundle;
  const RunParams& params = setup.params;
  const map::Robot& robot = bundle.map.robot;
  const double cycle_s = robot.cycle_s;
  RunReport report;

  // ---- set-up (may throw; allocates)
  std::map<std::string, ShapeRuntime> shapes;
  for (const Leg& leg : setup.mission.legs) {
    if (shapes.count(leg.shape) != 0) continue;
    const map::ShapeGeometry* geometry = bundle.find_shape(leg.shape);
    if (geometry == nullptr) throw Error("the bundle has no robot shape '" + leg.shape + "'");
    ShapeRuntime& s = shapes[leg.shape];
    s.world = margin_world(bundle, leg.shape, params.safety_margin_mm);
    if (params.safety_margin_mm > 0) {
      s.stalled = margin_world(bundle, leg.shape, kStalledMarginShare * params.safety_margin_mm);
    }
    s.exact = collision::make_collision_world(bundle, leg.shape);
    s.graph = planning::load_tangent_graph(bundle, leg.shape);
    s.radius_mm = geometry->radius_mm;
    s.planner = std::make_unique<planning::PathPlanner>(s.graph, s.radius_mm);
  }
  // Navigation functions per leg: the bundle's for named goals, computed now (within a corridor
  // around the leg's path) for others.
  std::vector<map::NavGrid> computed;
  computed.reserve(setup.mission.legs.size());
  std::vector<const map::NavGrid*> leg_grid(setup.mission.legs.size(), nullptr);
  {
    const std::vector<geometry::Polygon> pieces = planning::obstacle_pieces(bundle);
    Vec2 from = setup.start.position();
    for (std::size_t i = 0; i < setup.mission.legs.size(); ++i) {
      const Leg& leg = setup.mission.legs[i];
      const bool wants_nf =
          leg.ranking.value_or(params.controller.ranking) == dwa::Ranking::gdwa_rhc;
      if (wants_nf) {
        leg_grid[i] =
            leg.goal_name.empty() ? nullptr : bundle.find_nav_grid(leg.goal_name, leg.shape);
        if (leg_grid[i] == nullptr) {
          ShapeRuntime& s = shapes.at(leg.shape);
          const planning::FreeMask mask = planning::make_free_mask(
              bundle.map.table.width_mm, bundle.map.table.height_mm, pieces, s.radius_mm, 10.0);
          planning::NavFunctionOptions nf;
          std::vector<std::vector<Vec2>> corridor;
          const planning::PathResult path = s.planner->plan(from, leg.goal.position());
          if (path) {
            corridor.emplace_back(path.waypoints.begin(), path.waypoints.end());
            nf.corridor_mm = 1200.0;
            nf.corridor_paths = corridor;
          }
          computed.push_back(planning::compute_nav_function(mask, leg.goal.position(), nf));
          leg_grid[i] = &computed.back();
        }
      }
      from = leg.goal.position();
    }
  }

  dwa::RobotLimits limits{
      robot.wheel_base_mm, {robot.max_wheel_speed_mm_s, robot.max_wheel_accel_mm_s2}, cycle_s};
  dwa::Controller controller(shapes.at(setup.mission.legs.front().shape).world, limits,
                             params.controller);
  const dwa::ControllerParams base_params = params.controller;
  // Odometry faster than the robot's wheels can go is a fault (a rebooted drive counting from
  // zero, a corrupted frame), unless the caller set its own limit.
  can::SupervisorLimits supervisor_limits = setup.supervisor;
  if (supervisor_limits.max_wheel_speed_mm_s <= 0.0) {
    supervisor_limits.max_wheel_speed_mm_s = robot.max_wheel_speed_mm_s;
  }
  can::DriveSupervisor supervisor(supervisor_limits);
  Odometry odometry(robot.wheel_base_mm, setup.start);
  GridField field;
  std::vector<Vec2> waypoints;
  waypoints.reserve(4096);
  // The opponent as it is (true clearance) and as the controller checks it: grown by how far
  // it can come at its present speed while the robot stops (the check takes it as standing).
  std::array<Vec2, kOpponentSides> opponent_polygon{}, opponent_grown{};
  collision::MovingObstacle opponent_obstacle{opponent_grown};
  Vec2 opponent_last{NAN, NAN};
  planning::MovingObstacle opponent_disc;

  if (setup.log != nullptr) *setup.log << log_header() << "\n";
  // Commands in flight during the latency the controller compensates.
  std::array<dwa::WheelSpeeds, 16> pending{};
  const std::size_t pending_count = std::min<std::size_t>(
      pending.size(), static_cast<std::size_t>(
                          std::lround(std::max(0.0, params.latency_compensation_s) / cycle_s)));

  // ---- the loop (no allocation from here on)
  enum class Phase { drive, final_turn, done } phase = Phase::drive;
  std::size_t leg_index = 0;
  std::size_t target = 1;
  bool need_plan = true, recovering = false, shortest_recorded = false;
  // The NF knows only the walls, and only within its corridor round the path planned at the
  // start. With an opponent the planned path may go another way: longer (round the opponent;
  // the NF would lead into it) or shorter (the NF, outside its corridor, knows only the way it
  // was computed along and leads back to it). Then the DWA ranking follows the path: following
  // the NF there swung the robot between the two ways until the time limit (found by the soak).
  bool nf_other_way = false;
  double last_plan_s = -kInf, leg_start_s = 0.0;
  can::SendStatus last_send = can::SendStatus::ok;
  can::EnableStatus enable_status = can::EnableStatus::in_progress;
  const can::MonoTime t0 = setup.clock->now();
  Vec2 last_position =
      setup.truth != nullptr ? setup.truth->true_pose().position() : setup.start.position();
  bool finished = false, stop_requested = false;
  double stall_check_s = 0.0, stall_until_s = -1.0;
  Vec2 stall_anchor = setup.start.position();
  int stopped_cycles = 0;
  std::optional<OpponentPlayer> opponent_player;
  if (setup.opponent != nullptr) opponent_player.emplace(*setup.opponent);

  const auto finish = [&](RunOutcome outcome, const std::string& message) {
    if (finished) return;
    finished = true;
    report.outcome = outcome;
    report.message = message;
    supervisor.request_shutdown();
  };

  for (;;) {
    const can::MonoTime now = setup.clock->now();
    const double t = can::seconds(now - t0);
    const double compute_start_ms = thread_cpu_ms();
    setup.drives->poll(can::Duration{0});
    const can::DrivesFeedback& fb = setup.drives->feedback();
    const can::SupervisorDecision decision = supervisor.step({now, &fb, last_send, enable_status});
    const double left_mm = fb.wheels[0].position_mm, right_mm = fb.wheels[1].position_mm;
    if (decision.integrate_pose) {
      odometry.update(left_mm, right_mm);
    } else {
      odometry.hold(left_mm, right_mm);
    }
    // The command sent now acts latency_s later: plan from where the robot will be then,
    // driving the commands already on their way (wheels tracking them at the accel limit).
    Pose est = odometry.pose();
    dwa::WheelSpeeds measured{fb.wheels[0].velocity_mm_s, fb.wheels[1].velocity_mm_s};
    const Pose odometry_pose = est;
    if (pending_count > 0) predict(est, measured, pending, pending_count, limits, cycle_s);

    // Opponent this cycle.
    const bool has_opponent = setup.opponent != nullptr;
    Vec2 opponent_at{NAN, NAN};
    if (has_opponent) {
      const Vec2 robot_at =
          setup.truth != nullptr ? setup.truth->true_pose().position() : est.position();
      const OpponentPlayer::Step step = opponent_player->step(t, robot_at);
      const double dt = step.dt_s;
      opponent_at = step.position;
      disc_polygon(opponent_at, setup.opponent->radius_mm, opponent_polygon);
      const double opponent_speed_mm_s = dt > 0.0 && std::isfinite(opponent_last.x)
                                             ? geometry::distance(opponent_at, opponent_last) / dt
                                             : 0.0;
      opponent_last = opponent_at;
      const double robot_speed_mm_s =
          std::max(std::abs(fb.wheels[0].velocity_mm_s), std::abs(fb.wheels[1].velocity_mm_s));
      const double stop_s = robot_speed_mm_s / limits.wheels.max_accel_mm_s2 + cycle_s +
                            std::max(0.0, params.latency_compensation_s);
      disc_polygon(opponent_at, setup.opponent->radius_mm + opponent_speed_mm_s * stop_s,
                   opponent_grown);
      opponent_disc.center = opponent_at;
      opponent_disc.radius_mm = setup.opponent->radius_mm;
    }
    const std::span<const collision::MovingObstacle> moving =
        has_opponent ? std::span<const collision::MovingObstacle>(&opponent_obstacle, 1)
                     : std::span<const collision::MovingObstacle>();

    dwa::WheelSpeeds command{0.0, 0.0};
    const char* status = can::to_string(decision.mode);
    const Leg* leg =
        leg_index < setup.mission.legs.size() ? &setup.mission.legs[leg_index] : nullptr;
    if (setup.interrupt != nullptr && *setup.interrupt != 0 && !finished) {
      finish(RunOutcome::interrupted, "interrupted: stopping the drives");
    }
    if (decision.mode == can::SupervisorMode::stopped && !finished) {
      finish(RunOutcome::drive_fault,
             std::string("drives stopped: ") + can::to_string(decision.reason));
    }

    if (decision.mode == can::SupervisorMode::running && !finished && leg != nullptr) {
      ShapeRuntime& shape = shapes.at(leg->shape);
      controller.set_world(shape.world_at(est, t < stall_until_s));
      dwa::ControllerParams& cp = controller.params();
      cp = base_params;
      cp.no_reverse = base_params.no_reverse || leg->no_reverse;
      cp.ranking = leg->ranking.value_or(base_params.ranking);
      const Vec2 goal = leg->goal.position();
      const double to_goal = geometry::distance(est.position(), goal);

      // At the goal only when also slow enough to stop within the tolerance (latency or a fast
      // approach would carry the robot past it); a turn that drifted off goes back to driving.
      const double speed_mm_s = std::abs(dwa::linear_speed_mm_s(measured));
      const bool can_stop_here =
          speed_mm_s * speed_mm_s <= limits.wheels.max_accel_mm_s2 * params.goal_tolerance_mm;
      if (phase == Phase::drive && to_goal <= params.goal_tolerance_mm && can_stop_here) {
        phase = leg->final_heading ? Phase::final_turn : Phase::done;
      } else if (phase == Phase::final_turn && to_goal > 2.0 * params.goal_tolerance_mm) {
        phase = Phase::drive;
        need_plan = true;
      }
      if (phase == Phase::final_turn &&
          std::abs(wrap(leg->goal.theta_rad - est.theta_rad)) <= params.heading_tolerance_rad) {
        phase = Phase::done;
      }
      if (phase == Phase::done) {
        ++report.legs_reached;
        ++leg_index;
        phase = Phase::drive;
        need_plan = true;
        shortest_recorded = false;
        leg_start_s = t;
        if (leg_index == setup.mission.legs.size()) {
          finish(RunOutcome::reached, "reached");
        }
        command = dwa::braking_command(measured, limits.wheels.max_accel_mm_s2, cycle_s);
        status = "leg-done";
      } else if (t - leg_start_s > params.time_limit_s) {
        finish(RunOutcome::timed_out,
               std::string(phase == Phase::final_turn
                               ? "goal position reached but the turn to its heading is blocked; "
                               : "") +
                   "goal not reached within " +
                   std::to_string(static_cast<int>(params.time_limit_s)) + " s");
      } else if (phase == Phase::final_turn) {
        dwa::CycleInput in;
        in.pose = est;
        in.measured = measured;
        in.moving = moving;
        in.target = est.position() + Vec2{1000.0 * std::cos(leg->goal.theta_rad),
                                          1000.0 * std::sin(leg->goal.theta_rad)};
        cp.ranking = dwa::Ranking::dwa;
        cp.turn_first_threshold_rad = params.heading_tolerance_rad;
        const dwa::CycleResult r = controller.cycle(in);
        command = r.status == dwa::CycleStatus::turning_in_place
                      ? r.command
                      : dwa::braking_command(measured, limits.wheels.max_accel_mm_s2, cycle_s);
        status = "final-turn";
      } else {
        // Plan (or re-plan) the tangent-graph path from the estimate.
        if (params.global_planning || cp.ranking == dwa::Ranking::gdwa_rhc) {
          if (need_plan || t - last_plan_s >= params.replan_period_s) {
            if (has_opponent) {
              shape.planner->set_moving_obstacles(
                  std::span<const planning::MovingObstacle>(&opponent_disc, 1));
            }
            const planning::PathResult path = shape.planner->plan(est.position(), goal);
            last_plan_s = t;
            need_plan = false;
            if (!path) {
              // With an opponent on the table it may be the one in the way (wait for it to
              // move); when even the static obstacles leave no path, say so now rather than
              // at the time limit.
              bool blocked_for_good = !has_opponent;
              if (has_opponent) {
                shape.planner->clear_moving_obstacles();
                blocked_for_good = !shape.planner->plan(est.position(), goal);
              }
              if (blocked_for_good) {
                char text[160];
                std::snprintf(
                    text, sizeof text,
                    "no path from (%.0f, %.0f) to the goal at (%.0f, %.0f) for shape '%s'",
                    est.x_mm, est.y_mm, goal.x, goal.y, leg->shape.c_str());
                finish(RunOutcome::no_path, text);
              }
              waypoints.clear();
            } else {
              waypoints.assign(path.waypoints.begin(), path.waypoints.end());
              target = 1;
              nf_other_way = false;
              if (has_opponent && leg_grid[leg_index] != nullptr) {
                const double nf_mm = planning::nav_value(*leg_grid[leg_index], est.position());
                nf_other_way = std::isfinite(nf_mm) &&
                               (path.length_mm > kSameWayRatio * nf_mm + kSameWaySlack_mm ||
                                nf_mm > kSameWayRatio * path.length_mm + kSameWaySlack_mm);
              }
              // Recovery only when the robot outline itself overlaps an obstacle (dead
              // reckoning drifted): near one, the fulcrum inside an expanded polygon is normal
              // for a polygonal robot, and the path's first leg already leads out.
              recovering = path.start_moved && collision::footprint_touches(shape.exact, est);
              if (!shortest_recorded) {
                report.shortest_mm += path.length_mm;
                shortest_recorded = true;
              }
            }
          }
        } else {
          waypoints.assign({est.position(), goal});
          recovering = false;
        }
        // Stall watch: a robot that has not moved 30 mm in 2 s while driving (the NF can hold
        // a polygonal robot in a pocket its circumcircle model does not see) follows the path
        // with the DWA ranking for 3 s.
        if (t - stall_check_s >= 2.0) {
          if (geometry::distance(est.position(), stall_anchor) < 30.0) stall_until_s = t + 3.0;
          stall_anchor = est.position();
          stall_check_s = t;
        }
        if (!finished && waypoints.size() >= 2) {
          if (recovering &&
              geometry::distance(est.position(), waypoints[1]) <= params.goal_tolerance_mm) {
            recovering = false;  // out: follow the path from here
          }
          while (!recovering && target + 1 < waypoints.size() &&
                 geometry::distance(est.position(), waypoints[target]) <
                     params.waypoint_switch_mm) {
            ++target;
          }
          dwa::CycleInput in;
          in.pose = est;
          in.measured = measured;
          in.moving = moving;
          in.target = waypoints[target];
          in.stop_at_target = target + 1 == waypoints.size();
          if (recovering && target == 1) {
            // Out of the obstacle first, towards its escape point, by whatever motion does not
            // deepen the overlap (turning on the spot usually does).
            cp.ranking = dwa::Ranking::dwa;
            cp.turn_first_threshold_rad = kInf;
            in.stop_at_target = false;
          } else if (cp.ranking == dwa::Ranking::gdwa_rhc &&
                     (to_goal <= params.final_approach_mm || leg_grid[leg_index] == nullptr ||
                      t < stall_until_s || nf_other_way ||
                      !std::isfinite(planning::nav_value(*leg_grid[leg_index], est.position())))) {
            // DWA ranking along the path where the NF cannot lead: its cells are blocked closer
            // to obstacles than the circumcircle clearance (the polygonal robot may go nearer,
            // and the goal itself may lie there), and near the goal the NF is flat.
            cp.ranking = dwa::Ranking::dwa;
          } else if (cp.ranking == dwa::Ranking::gdwa_rhc) {
            field.grid = leg_grid[leg_index];
            in.field = field.grid != nullptr ? &field : nullptr;
          }
          const dwa::CycleResult r = controller.cycle(in);
          command = r.command;
          status = dwa::to_string(r.status);
        } else {
          command = dwa::braking_command(measured, limits.wheels.max_accel_mm_s2, cycle_s);
          status = "waiting-for-path";
        }
      }
    }

    // Send what the supervisor allows.
    switch (decision.action) {
      case can::DriveAction::send_setpoints:
        last_send = setup.drives->send_velocity(command.left_mm_s, command.right_mm_s);
        break;
      case can::DriveAction::send_zero:
        command = {0.0, 0.0};
        last_send = setup.drives->send_velocity(0.0, 0.0);
        break;
      case can::DriveAction::send_zero_and_enable:
        command = {0.0, 0.0};
        last_send = setup.drives->send_velocity(0.0, 0.0);
        enable_status = setup.drives->enable(now);
        break;
      case can::DriveAction::idle:
        command = {0.0, 0.0};
        last_send = setup.drives->idle();
        break;
      case can::DriveAction::nothing:
        command = {0.0, 0.0};
        break;
    }
    if (pending_count > 0) {  // the queue of commands still in flight, oldest first
      for (std::size_t i = 0; i + 1 < pending_count; ++i) pending[i] = pending[i + 1];
      pending[pending_count - 1] = command;
    }
    const double compute_ms = thread_cpu_ms() - compute_start_ms;
    report.worst_cycle_ms = std::max(report.worst_cycle_ms, compute_ms);
    ++report.cycles;

    // Bookkeeping: travelled path, true clearance, the log.
    const Pose shown = setup.truth != nullptr ? setup.truth->true_pose() : est;
    report.path_length_mm += geometry::distance(shown.position(), last_position);
    last_position = shown.position();
    const std::string& shape_name =
        setup.mission.legs[std::min(leg_index, setup.mission.legs.size() - 1)].shape;
    if (setup.truth != nullptr) {
      const double c = true_clearance(
          shapes.at(shape_name).exact, shown,
          has_opponent ? std::span<const Vec2>(opponent_polygon) : std::span<const Vec2>());
      report.min_clearance_mm =
          std::isnan(report.min_clearance_mm) ? c : std::min(report.min_clearance_mm, c);
      if (c <= 0.0 && !finished)
        finish(RunOutcome::collision, "collision: the robot touched an obstacle");
    }
    if (setup.log != nullptr) {
      char row[512];
      const double vl =
          setup.truth != nullptr ? setup.truth->wheel_speed_mm_s(0) : measured.left_mm_s;
      const double vr =
          setup.truth != nullptr ? setup.truth->wheel_speed_mm_s(1) : measured.right_mm_s;
      std::snprintf(
          row, sizeof row,
          "%.3f,%.3f,%.3f,%.6f,%.2f,%.2f,%.2f,%.2f,%s,%.3f,%.3f,%.6f,%s,%zu,%.1f,%.1f,%.3f\n", t,
          shown.x_mm, shown.y_mm, shown.theta_rad, vl, vr, command.left_mm_s, command.right_mm_s,
          shape_name.c_str(), odometry_pose.x_mm, odometry_pose.y_mm, odometry_pose.theta_rad,
          status, leg_index, opponent_at.x, opponent_at.y, compute_ms);
      *setup.log << row;
    }

    if (decision.mode == can::SupervisorMode::done) break;
    if (decision.mode == can::SupervisorMode::stopped) {
      // Zero went out this cycle; one more, then report.
      if (++stopped_cycles >= 2) break;
    }
    (void)stop_requested;
    report.time_s = t;
    setup.clock->next_cycle(cycle_s);
  }

  if (report.outcome == RunOutcome::reached) {
    char text[200];
    std::snprintf(text, sizeof text, "reached %d of %zu goals", report.legs_reached,
                  setup.mission.legs.size());
    report.message = text;
  }
  return report;
}

}  // namespace nav::run
