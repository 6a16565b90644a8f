#include "nav/run/feasibility.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>

#include "nav/collision/free_distance.hpp"
#include "nav/collision/motion.hpp"
#include "nav/core/error.hpp"
#include "nav/geometry/kinematics.hpp"
#include "nav/geometry/polygon.hpp"

namespace nav::run {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
// A chosen heading stays this much (rad) more than the tolerance inside its interval: the
// ends touch, and a robot that ends the tolerance off must not.
constexpr double kExtraKeepOff_rad = 1e-3;

std::string number(double v) {
  char text[40];
  std::snprintf(text, sizeof text, std::abs(v - std::round(v)) < 0.05 ? "%.0f" : "%.1f", v);
  return std::string(text) == "-0" ? "0" : text;
}

bool inside_table(const map::Table& t, geometry::Vec2 p) {
  return p.x >= 0.0 && p.x <= t.width_mm && p.y >= 0.0 && p.y <= t.height_mm;
}

void add_unique(std::vector<int>& list, int value) {
  if (std::find(list.begin(), list.end(), value) == list.end()) list.push_back(value);
}

// Into [0, 2 pi).
double positive_angle(double a) {
  a = std::fmod(a, kTwoPi);
  return a < 0.0 ? a + kTwoPi : a;
}

}  // namespace

Feasibility::Feasibility(const map::Bundle& bundle, const collision::CollisionWorld& world)
    : bundle_(&bundle), world_(&world) {
  robot_only_.shape = world.shape;
  robot_only_.robot = world.robot;
  robot_only_.robot_radius_mm = world.robot_radius_mm;
}

PoseFit Feasibility::at(const geometry::Pose& pose) const {
  PoseFit fit;
  const map::Table& table = bundle_->map.table;
  fit.off_table = !inside_table(table, pose.position());
  for (const geometry::Vec2 v : world_->robot) {
    const geometry::Vec2 w = geometry::to_world(pose, v);
    // On the edge touches the border piece beyond it (closed sets).
    if (!(w.x > 0.0 && w.x < table.width_mm && w.y > 0.0 && w.y < table.height_mm)) fit.edge = true;
  }
  if (!collision::footprint_touches(*world_, pose)) return fit;
  // Something is touched: which obstacle, one piece at a time with the same test.
  for (const collision::WorldPiece& piece : world_->pieces) {
    const collision::MovingObstacle one{
        std::span<const geometry::Vec2>(world_->vertices.data() + piece.first, piece.count)};
    if (!collision::footprint_touches(robot_only_, pose,
                                      std::span<const collision::MovingObstacle>(&one, 1))) {
      continue;
    }
    const auto k = static_cast<std::size_t>(piece.obstacle);
    if (k < bundle_->obstacles.size() && bundle_->obstacles[k].border) {
      fit.edge = true;
    } else {
      add_unique(fit.obstacles, piece.obstacle);
    }
  }
  return fit;
}

HeadingFit Feasibility::any_heading(geometry::Vec2 position, double preferred_rad,
                                    double keep_off_rad) const {
  HeadingFit r;
  if (!inside_table(bundle_->map.table, position)) {
    r.blocked.off_table = true;
    return r;
  }
  const int samples = static_cast<int>(std::lround(360.0 / kHeadingSample_deg));
  const auto covered = [&](double theta) {
    for (const auto& [from, to] : r.intervals) {
      if (positive_angle(theta - from) <= to - from) return true;
    }
    return false;
  };
  for (int k = 0; k < samples; ++k) {
    const double theta = -std::numbers::pi + kTwoPi * k / samples;
    if (covered(theta)) continue;
    const geometry::Pose pose{position.x, position.y, theta};
    const PoseFit fit = at(pose);
    if (!fit.fits()) {
      r.blocked.edge = r.blocked.edge || fit.edge;
      for (int o : fit.obstacles) add_unique(r.blocked.obstacles, o);
      continue;
    }
    // The exact ends of this sample's fitting interval: how far it turns each way untouched
    // (the borders are pieces too, so the table's edge stops the turn as well).
    const collision::CollisionResult ccw = collision::free_distance_along(
        *world_, collision::turn_in_place_motion(pose, true), kTwoPi);
    if (ccw.status == collision::CollisionStatus::free) {
      r.fits_somewhere = r.fits_everywhere = true;
      r.intervals.clear();
      r.blocked = {};
      return r;
    }
    const collision::CollisionResult cw = collision::free_distance_along(
        *world_, collision::turn_in_place_motion(pose, false), kTwoPi);
    if (ccw.status != collision::CollisionStatus::contact ||
        cw.status != collision::CollisionStatus::contact) {
      continue;  // not a clean start (numerically touching): the next sample decides
    }
    r.intervals.emplace_back(theta - cw.progress, theta + ccw.progress);
  }
  if (r.intervals.empty()) return r;
  r.fits_somewhere = true;
  r.blocked = {};
  double best = std::numeric_limits<double>::infinity();
  for (const auto& [from, to] : r.intervals) {
    const double keep =
        std::min(std::max(keep_off_rad, 0.0) + kExtraKeepOff_rad, 0.5 * (to - from));
    const double a = from + keep, b = to - keep;
    const double rel = a + positive_angle(preferred_rad - a);  // in [a, a + 2 pi)
    double distance = 0.0, heading = rel;
    if (rel > b) {
      const double past_b = rel - b, before_a = a + kTwoPi - rel;
      distance = std::min(past_b, before_a);
      heading = past_b <= before_a ? b : a;
    }
    if (distance < best) {
      best = distance;
      r.heading_rad = geometry::wrap_angle(heading);
    }
  }
  return r;
}

std::string Feasibility::describe(const PoseFit& fit) const {
  std::vector<std::string> names;
  for (int o : fit.obstacles) names.push_back("'" + bundle_->obstacles.at(o).name + "'");
  constexpr std::size_t kShown = 4;
  std::string text;
  if (!names.empty()) {
    text = names.size() == 1 ? "obstacle " : "obstacles ";
    const std::size_t shown = std::min(names.size(), kShown);
    for (std::size_t i = 0; i < shown; ++i) {
      if (i > 0) text += (i + 1 == shown && shown == names.size() && !fit.edge) ? " and " : ", ";
      text += names[i];
    }
    if (names.size() > shown) text += " and " + std::to_string(names.size() - shown) + " more";
  }
  if (fit.edge) text += text.empty() ? "the table's edge" : " and the table's edge";
  return text;
}

std::string describe_point(geometry::Vec2 p) {
  return "(" + number(p.x) + ", " + number(p.y) + ")";
}

std::string describe_degrees(double rad) { return number(rad * kRadToDeg) + " deg"; }

std::string describe_pose(const geometry::Pose& pose) {
  return "(" + number(pose.x_mm) + ", " + number(pose.y_mm) + ", " +
         describe_degrees(pose.theta_rad) + ")";
}

std::string describe_misfit(const Feasibility& check, const PoseFit& fit, double margin_mm,
                            bool every_heading, double tolerance_mm) {
  if (fit.off_table) {
    const map::Table& t = check.bundle().map.table;
    return "is outside the table (" + number(t.width_mm) + " x " + number(t.height_mm) + " mm)";
  }
  std::string text = "the outline of shape '" + check.world().shape + "'";
  if (margin_mm > 0) text += ", grown by the " + number(margin_mm) + " mm safety margin,";
  if (margin_mm < 0) text += ", shrunk by the " + number(-margin_mm) + " mm safety margin,";
  text += " overlaps " + check.describe(fit);
  if (every_heading) text += " at every heading";
  if (tolerance_mm > 0) {
    text += std::string(every_heading ? "," : "") + " anywhere within the " + number(tolerance_mm) +
            " mm goal tolerance";
  }
  return text;
}

collision::CollisionWorld make_shrunk_world(const map::Bundle& bundle, const std::string& shape,
                                            double margin_mm) {
  const map::RobotShape* robot = bundle.map.robot.find_shape(shape);
  const map::ShapeGeometry* geometry = bundle.find_shape(shape);
  if (robot == nullptr || geometry == nullptr || !(margin_mm > 0)) {
    return collision::make_collision_world(bundle, shape);  // throws for an unknown shape
  }
  const geometry::Polygon shrunk = geometry::offset_polygon(robot->polygon, -margin_mm);
  // A margin the outline cannot lose (thinner than twice it somewhere): the exact outline.
  if (shrunk.size() < 3 || !(geometry::signed_area(shrunk) > 0) ||
      geometry::locate(shrunk, {0.0, 0.0}) != geometry::Side::inside) {
    return collision::make_collision_world(bundle, shape);
  }
  return collision::make_collision_world(shrunk, geometry->pieces, shape);
}

void check_start_feasibility(const map::Bundle& bundle, const std::string& first_shape,
                             const geometry::Pose& start, const RunParams& params,
                             const std::optional<geometry::Pose>& true_start) {
  if (true_start) {
    // The simulated robot stands there: any touch is a collision at the first cycle.
    const collision::CollisionWorld exact = collision::make_collision_world(bundle, first_shape);
    const Feasibility check(bundle, exact);
    const PoseFit fit = check.at(*true_start);
    if (!fit.fits()) {
      const bool same = true_start->x_mm == start.x_mm && true_start->y_mm == start.y_mm &&
                        true_start->theta_rad == start.theta_rad;
      throw Error((same ? "start "
                        : "the simulated robot's true start (--start with "
                          "sim.start_error) ") +
                  describe_pose(*true_start) + ": " + describe_misfit(check, fit, 0.0, false));
    }
  }
  {
    // The start as told: within the safety margin of an obstacle is a placement error the
    // controller backs out of; deeper, the robot cannot be there.
    const collision::CollisionWorld shrunk =
        make_shrunk_world(bundle, first_shape, params.safety_margin_mm);
    const Feasibility check(bundle, shrunk);
    const PoseFit fit = check.at(start);
    if (!fit.fits()) {
      throw Error("start " + describe_pose(start) + ": " +
                  describe_misfit(check, fit, -std::max(params.safety_margin_mm, 0.0), false));
    }
  }
}

std::vector<ChosenHeading> check_mission_feasibility(
    const map::Bundle& bundle, Mission& mission, const geometry::Pose& start,
    const RunParams& params, const std::optional<geometry::Pose>& true_start) {
  std::vector<ChosenHeading> chosen;
  if (mission.legs.empty()) return chosen;
  check_start_feasibility(bundle, mission.legs.front().shape, start, params, true_start);
  geometry::Vec2 from = start.position();
  double from_heading = start.theta_rad;
  for (std::size_t i = 0; i < mission.legs.size(); ++i) {
    Leg& leg = mission.legs[i];
    std::string what = "goal " + std::to_string(i + 1);
    if (!leg.goal_name.empty()) what += " '" + leg.goal_name + "'";
    const geometry::Vec2 to = leg.goal.position();
    // The bearing it arrives on: from the previous goal (or the start) straight to this one.
    const double bearing = geometry::distance(from, to) > 1.0
                               ? std::atan2(to.y - from.y, to.x - from.x)
                               : from_heading;
    const std::optional<double> heading = check_goal_feasibility(
        bundle, leg.shape, leg.goal, leg.final_heading, bearing, params, what);
    if (heading) {
      // It fits only at some headings: the robot must end at one of them.
      leg.goal.theta_rad = *heading;
      leg.final_heading = true;
      chosen.push_back({i, *heading, bearing});
    }
    from = to;
    from_heading = leg.final_heading ? leg.goal.theta_rad : bearing;
  }
  return chosen;
}

namespace {
collision::CollisionWorld make_offset_world(const map::Bundle& bundle, const std::string& shape,
                                            double offset_mm) {
  return offset_mm < 0 ? make_shrunk_world(bundle, shape, -offset_mm)
                       : collision::make_collision_world(bundle, shape, offset_mm);
}
}  // namespace

std::optional<double> check_goal_feasibility(const map::Bundle& bundle, const std::string& shape,
                                             const geometry::Pose& goal, bool has_heading,
                                             double bearing_rad, const RunParams& params,
                                             const std::string& what) {
  const double margin_mm = std::max(params.safety_margin_mm, 0.0);
  const double tolerance_mm = std::max(params.goal_tolerance_mm, 0.0);
  // The robot stops anywhere within the goal tolerance: a goal is impossible only when the
  // grown outline overlaps at every position that close, i.e. when the outline grown by
  // margin - tolerance (shrunk, for a tolerance wider than the margin) overlaps at the goal. A
  // translation by d never leaves the outline shrunk by d.
  const collision::CollisionWorld lenient =
      make_offset_world(bundle, shape, margin_mm - tolerance_mm);
  const Feasibility lenient_check(bundle, lenient);
  const auto refuse = [&](const PoseFit& fit, bool every_heading) {
    const std::string where = has_heading ? describe_pose(goal) : describe_point(goal.position());
    // Named as the controller sees it: its grown outline, anywhere within the tolerance.
    const collision::CollisionWorld grown =
        collision::make_collision_world(bundle, shape, margin_mm);
    const Feasibility named(bundle, grown);
    return Error(what + " " + where + ": " +
                 describe_misfit(named, fit, margin_mm, every_heading, tolerance_mm));
  };
  if (has_heading) {
    const PoseFit fit = lenient_check.at(goal);
    if (!fit.fits()) throw refuse(fit, false);
    return std::nullopt;
  }
  // Without a heading: one at which the grown outline fits at the goal itself, else one at which
  // it fits within the tolerance.
  const collision::CollisionWorld grown = collision::make_collision_world(bundle, shape, margin_mm);
  const Feasibility check(bundle, grown);
  HeadingFit fit = check.any_heading(goal.position(), bearing_rad, params.heading_tolerance_rad);
  if (!fit.fits_somewhere) {
    fit = lenient_check.any_heading(goal.position(), bearing_rad, params.heading_tolerance_rad);
  }
  if (!fit.fits_somewhere) throw refuse(fit.blocked, true);
  if (fit.fits_everywhere) return std::nullopt;
  return fit.heading_rad;
}

}  // namespace nav::run
