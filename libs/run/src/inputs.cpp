// Parameters, missions and opponents from YAML, with FILE:LINE:COL errors.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <sstream>

#include "nav/geometry/parse.hpp"
#include "nav/run/mission.hpp"
#include "nav/run/params.hpp"
#include "nav/sensing/sim_sensors.hpp"
#include "nav/yamlio/reader.hpp"

namespace nav::run {
namespace {

using yamlio::Reader;
constexpr double kDeg = std::numbers::pi / 180.0;

const YAML::Node* value(const std::vector<Reader::Entry>& entries, const char* key) {
  const Reader::Entry* e = Reader::find(entries, key);
  return e == nullptr ? nullptr : &e->value;
}

}  // namespace

RunParams load_params_file(const std::string& path, const RunParams& defaults) {
  const Reader r(path);
  const YAML::Node root = yamlio::parse(yamlio::read_file(path), path);
  RunParams p = defaults;
  if (root.IsNull()) return p;
  const auto top = r.mapping(root, "the parameters", {"controller", "goal", "path", "sim"});
  if (const YAML::Node* c = value(top, "controller")) {
    const auto e =
        r.mapping(*c, "controller",
                  {"ranking", "sampling", "resolution", "weights", "latency_s",
                   "clearance_lookahead_mm", "horizon_s", "turn_first_threshold_deg", "max_checks",
                   "time_budget_s", "no_reverse", "disc_dwell_s", "max_disc_checks"});
    if (const YAML::Node* v = value(e, "disc_dwell_s")) {
      p.controller.disc_dwell_s = r.non_negative(*v, "controller.disc_dwell_s");
    }
    if (const YAML::Node* v = value(e, "max_disc_checks")) {
      p.controller.max_disc_checks = r.integer(*v, "controller.max_disc_checks", 0, 4096);
    }
    dwa::ControllerParams& cp = p.controller;
    if (const YAML::Node* v = value(e, "latency_s")) {
      p.latency_compensation_s = r.non_negative(*v, "controller.latency_s");
    }
    if (const YAML::Node* v = value(e, "ranking")) {
      cp.ranking = *dwa::parse_ranking(r.word(*v, "controller.ranking", {"dwa", "gdwa-rhc"}));
    }
    if (const YAML::Node* v = value(e, "sampling")) {
      cp.sampler.kind = *dwa::parse_sampler_kind(r.word(
          *v, "controller.sampling", {"grid", "radial", "stochastic-grid", "stochastic-radial"}));
    }
    if (const YAML::Node* v = value(e, "resolution")) {
      cp.sampler.resolution = r.integer(*v, "controller.resolution", 2, 200);
    }
    if (const YAML::Node* w = value(e, "weights")) {
      const auto we = r.mapping(*w, "controller.weights", {"heading", "clearance", "velocity"});
      if (const YAML::Node* v = value(we, "heading"))
        cp.weights.heading = r.non_negative(*v, "weights.heading");
      if (const YAML::Node* v = value(we, "clearance"))
        cp.weights.clearance = r.non_negative(*v, "weights.clearance");
      if (const YAML::Node* v = value(we, "velocity"))
        cp.weights.velocity = r.non_negative(*v, "weights.velocity");
    }
    if (const YAML::Node* v = value(e, "clearance_lookahead_mm")) {
      cp.clearance_lookahead_mm = r.non_negative(*v, "controller.clearance_lookahead_mm");
    }
    if (const YAML::Node* v = value(e, "horizon_s"))
      cp.horizon_s = r.positive(*v, "controller.horizon_s");
    if (const YAML::Node* v = value(e, "turn_first_threshold_deg")) {
      cp.turn_first_threshold_rad = r.positive(*v, "controller.turn_first_threshold_deg") * kDeg;
    }
    if (const YAML::Node* v = value(e, "max_checks")) {
      cp.max_checks = r.integer(*v, "controller.max_checks", 0, 1 << 30);
    }
    if (const YAML::Node* v = value(e, "time_budget_s")) {
      cp.time_budget_s = r.non_negative(*v, "controller.time_budget_s");
    }
    if (const YAML::Node* v = value(e, "no_reverse"))
      cp.no_reverse = r.boolean(*v, "controller.no_reverse");
  }
  if (const YAML::Node* g = value(top, "goal")) {
    const auto e = r.mapping(*g, "goal",
                             {"tolerance_mm", "heading_tolerance_deg", "time_limit_s",
                              "dock_margin_mm", "dock_speed_mm_s"});
    if (const YAML::Node* v = value(e, "tolerance_mm"))
      p.goal_tolerance_mm = r.positive(*v, "goal.tolerance_mm");
    if (const YAML::Node* v = value(e, "heading_tolerance_deg")) {
      p.heading_tolerance_rad = r.positive(*v, "goal.heading_tolerance_deg") * kDeg;
    }
    if (const YAML::Node* v = value(e, "time_limit_s"))
      p.time_limit_s = r.positive(*v, "goal.time_limit_s");
    if (const YAML::Node* v = value(e, "dock_margin_mm"))
      p.dock_margin_mm = r.non_negative(*v, "goal.dock_margin_mm");
    if (const YAML::Node* v = value(e, "dock_speed_mm_s"))
      p.dock_speed_mm_s = r.positive(*v, "goal.dock_speed_mm_s");
  }
  if (const YAML::Node* g = value(top, "path")) {
    const auto e =
        r.mapping(*g, "path",
                  {"waypoint_switch_mm", "replan_period_s", "global_planning", "safety_margin_mm",
                   "final_approach_mm", "margin_sigma_k", "max_safety_margin_mm"});
    if (const YAML::Node* v = value(e, "margin_sigma_k")) {
      p.margin_sigma_k = r.non_negative(*v, "path.margin_sigma_k");
    }
    if (const YAML::Node* v = value(e, "max_safety_margin_mm")) {
      p.max_safety_margin_mm = r.non_negative(*v, "path.max_safety_margin_mm");
    }
    if (const YAML::Node* v = value(e, "final_approach_mm")) {
      p.final_approach_mm = r.non_negative(*v, "path.final_approach_mm");
    }
    if (const YAML::Node* v = value(e, "safety_margin_mm")) {
      p.safety_margin_mm = r.non_negative(*v, "path.safety_margin_mm");
    }
    if (const YAML::Node* v = value(e, "waypoint_switch_mm")) {
      p.waypoint_switch_mm = r.non_negative(*v, "path.waypoint_switch_mm");
    }
    if (const YAML::Node* v = value(e, "replan_period_s"))
      p.replan_period_s = r.positive(*v, "path.replan_period_s");
    if (const YAML::Node* v = value(e, "global_planning"))
      p.global_planning = r.boolean(*v, "path.global_planning");
  }
  if (const YAML::Node* g = value(top, "sim")) {
    const auto e = r.mapping(*g, "sim",
                             {"latency_s", "ticks_per_mm", "slip_stddev", "seed", "start_error",
                              "localisation", "detector"});
    p.sim_sensors = sensing::read_sim_sensors(r, *g);
    if (const YAML::Node* v = value(e, "start_error")) {
      const auto d = r.numbers(*v, 3, "sim.start_error", "[dx_mm, dy_mm, dtheta_deg]");
      p.sim_start_error = {d[0], d[1], d[2] * kDeg};
    }
    if (const YAML::Node* v = value(e, "latency_s"))
      p.sim_latency_s = r.non_negative(*v, "sim.latency_s");
    if (const YAML::Node* v = value(e, "ticks_per_mm"))
      p.sim_ticks_per_mm = r.non_negative(*v, "sim.ticks_per_mm");
    if (const YAML::Node* v = value(e, "slip_stddev"))
      p.sim_slip_stddev = r.non_negative(*v, "sim.slip_stddev");
    if (const YAML::Node* v = value(e, "seed")) {
      p.seed = static_cast<std::uint64_t>(r.integer(*v, "sim.seed", 0, 1 << 30));
    }
  }
  if (p.max_safety_margin_mm < p.safety_margin_mm) p.max_safety_margin_mm = p.safety_margin_mm;
  return p;
}

Leg parse_goal_argument(const std::string& text, const map::Map& map) {
  Leg leg;
  if (const map::Goal* g = map.find_goal(text)) {
    leg.goal_name = g->name;
    leg.goal = g->pose;
    return leg;
  }
  const std::optional<geometry::PointOrPose> p = geometry::try_parse_point_or_pose(text);
  if (!p) {
    std::string names;
    for (const map::Goal& g : map.goals) names += (names.empty() ? "" : ", ") + g.name;
    throw Error("goal '" + text + "' is neither a goal of the map (" + names +
                ") nor X,Y or X,Y,DEG in mm and degrees");
  }
  leg.goal = p->pose;
  leg.final_heading = p->has_heading;
  return leg;
}

Mission load_mission_file(const std::string& path, const map::Map& map) {
  const Reader r(path);
  const YAML::Node root = yamlio::parse(yamlio::read_file(path), path);
  const auto top = r.mapping(root, "the mission file", {"mission"});
  const Reader::Entry& list = r.require(top, "mission", "the mission file", root, "a list of legs");
  if (!list.value.IsSequence() || list.value.size() == 0) {
    r.fail(r.at(list.value, &list.key),
           "mission must be a non-empty list of legs {goal, shape, no_reverse, ranking}");
  }
  Mission m;
  for (std::size_t i = 0; i < list.value.size(); ++i) {
    const YAML::Node& node = list.value[i];
    const std::string what = "mission leg " + std::to_string(i + 1);
    const auto e = r.mapping(node, what, {"goal", "shape", "no_reverse", "ranking"});
    const Reader::Entry& goal =
        r.require(e, "goal", what, node, "a goal name or [x_mm, y_mm, theta_deg]");
    Leg leg;
    if (goal.value.IsScalar()) {
      const map::Goal* g = map.find_goal(goal.value.Scalar());
      if (g == nullptr)
        r.fail(goal.value, what + ": the map has no goal '" + goal.value.Scalar() + "'");
      leg.goal_name = g->name;
      leg.goal = g->pose;
    } else if (goal.value.IsSequence() && goal.value.size() == 2) {
      const geometry::Vec2 p = r.point(goal.value, what + " goal");
      leg.goal = {p.x, p.y, 0.0};
      leg.final_heading = false;
    } else {
      const auto v = r.numbers(goal.value, 3, what + " goal",
                               "a goal name, [x_mm, y_mm] or [x_mm, y_mm, theta_deg]");
      leg.goal = {v[0], v[1], v[2] * kDeg};
    }
    if (const YAML::Node* v = value(e, "shape")) {
      leg.shape = r.string(*v, what + " shape");
      if (map.robot.find_shape(leg.shape) == nullptr)
        r.fail(*v, what + ": the robot has no shape '" + leg.shape + "'");
    }
    if (const YAML::Node* v = value(e, "no_reverse"))
      leg.no_reverse = r.boolean(*v, what + " no_reverse");
    if (const YAML::Node* v = value(e, "ranking")) {
      leg.ranking = dwa::parse_ranking(r.word(*v, what + " ranking", {"dwa", "gdwa-rhc"}));
    }
    m.legs.push_back(leg);
  }
  return m;
}

OpponentScript load_opponent_file(const std::string& path) {
  const Reader r(path);
  const YAML::Node root = yamlio::parse(yamlio::read_file(path), path);
  const auto top = r.mapping(root, "the opponent file", {"opponent"});
  const Reader::Entry& o =
      r.require(top, "opponent", "the opponent file", root, "the opponent's script");
  const auto e = r.mapping(
      o.value, "opponent",
      {"radius_mm", "speed_mm_s", "accel_mm_s2", "start_s", "loop", "give_way_mm", "waypoints"},
      &o.key);
  OpponentScript s;
  if (const YAML::Node* v = value(e, "radius_mm"))
    s.radius_mm = r.positive(*v, "opponent.radius_mm");
  if (const YAML::Node* v = value(e, "speed_mm_s"))
    s.speed_mm_s = r.non_negative(*v, "opponent.speed_mm_s");
  if (const YAML::Node* v = value(e, "accel_mm_s2"))
    s.accel_mm_s2 = r.non_negative(*v, "opponent.accel_mm_s2");
  if (const YAML::Node* v = value(e, "start_s")) s.start_s = r.non_negative(*v, "opponent.start_s");
  if (const YAML::Node* v = value(e, "loop")) s.loop = r.boolean(*v, "opponent.loop");
  if (const YAML::Node* v = value(e, "give_way_mm"))
    s.give_way_mm = r.non_negative(*v, "opponent.give_way_mm");
  const Reader::Entry& w = r.require(e, "waypoints", "opponent", o.value, "[[x_mm, y_mm], ...]");
  if (!w.value.IsSequence() || w.value.size() == 0)
    r.fail(w.value, "opponent.waypoints must be a non-empty list of [x_mm, y_mm]");
  for (std::size_t i = 0; i < w.value.size(); ++i) {
    s.waypoints.push_back(r.point(w.value[i], "opponent waypoint " + std::to_string(i + 1)));
  }
  return s;
}

namespace {
// A leg of `length_mm` driven from a stop to a stop at up to `speed` with `accel` (a
// trapezoidal or, when short, triangular speed profile): its duration, and how far along it
// is after `t_s`.
double leg_duration_s(double length_mm, double speed, double accel) {
  if (accel <= 0.0) return length_mm / speed;
  const double ramp_mm = speed * speed / accel;  // accelerating and braking together
  return length_mm >= ramp_mm ? length_mm / speed + speed / accel
                              : 2.0 * std::sqrt(length_mm / accel);
}
double leg_travel_mm(double length_mm, double speed, double accel, double t_s) {
  if (accel <= 0.0) return std::min(length_mm, t_s * speed);
  const double top = std::min(speed, std::sqrt(length_mm * accel));  // reached mid-leg
  const double ramp_s = top / accel;
  const double cruise_s = (length_mm - top * ramp_s) / top;
  if (t_s <= ramp_s) return 0.5 * accel * t_s * t_s;
  if (t_s <= ramp_s + cruise_s) return 0.5 * top * ramp_s + top * (t_s - ramp_s);
  const double left_s = std::max(0.0, 2.0 * ramp_s + cruise_s - t_s);
  return std::max(0.0, length_mm - 0.5 * accel * left_s * left_s);
}
}  // namespace

geometry::Vec2 OpponentScript::position_at(double t_s) const {
  if (waypoints.size() == 1 || t_s <= start_s || speed_mm_s <= 0) return waypoints.front();
  double t = t_s - start_s;
  // Duration of one pass (back to the start when looping).
  double total_s = 0;
  const std::size_t n = waypoints.size();
  const std::size_t segments = loop ? n : n - 1;
  for (std::size_t i = 0; i < segments; ++i) {
    total_s += leg_duration_s(geometry::distance(waypoints[i], waypoints[(i + 1) % n]), speed_mm_s,
                              accel_mm_s2);
  }
  if (total_s <= 0) return waypoints.front();
  if (loop) {
    t = std::fmod(t, total_s);
    if (t < 0) t += total_s;  // a script run backwards (an opponent turning back)
  } else if (t >= total_s) {
    return waypoints.back();
  }
  for (std::size_t i = 0; i < segments; ++i) {
    const geometry::Vec2 a = waypoints[i], b = waypoints[(i + 1) % n];
    const double len = geometry::distance(a, b);
    const double leg_s = leg_duration_s(len, speed_mm_s, accel_mm_s2);
    if (t <= leg_s) {
      return len > 0 ? a + (b - a) * (leg_travel_mm(len, speed_mm_s, accel_mm_s2, t) / len) : a;
    }
    t -= leg_s;
  }
  return waypoints.back();
}

OpponentPlayer::Step OpponentPlayer::step(double t_s, geometry::Vec2 robot) {
  constexpr double kTurnBackAfter_s = 2.0;
  const double dt = t_s - last_t_s_;
  last_t_s_ = t_s;
  if (direction_ < 0.0 && script_t_s_ - dt <= script_->start_s) {
    direction_ = 1.0;  // back at the start of its route: forwards again
  }
  const double next_t = script_t_s_ + direction_ * dt;
  bool advance = true;
  if (script_->give_way_mm > 0.0) {
    const double d_next = geometry::distance(script_->position_at(next_t), robot);
    advance = d_next >= script_->give_way_mm ||
              d_next >= geometry::distance(script_->position_at(script_t_s_), robot);
  }
  if (advance) {
    script_t_s_ = next_t;
    waiting_s_ = 0.0;
  } else if ((waiting_s_ += dt) >= kTurnBackAfter_s) {
    direction_ = -direction_;
    waiting_s_ = 0.0;
  }
  return {script_->position_at(script_t_s_), dt};
}

}  // namespace nav::run
