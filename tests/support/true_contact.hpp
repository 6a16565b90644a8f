#pragma once
// The independent contact check of closed-loop runs (scenario suite, soak, fault injection):
// the logged true pose -> the robot outline of the logged shape -> exact polygon intersection
// (exact orientation predicates, nav::geometry_exact) against every obstacle polygon of the map,
// the table's edges and the opponent's disc. Not the controller's collision code.

#include <cmath>
#include <istream>
#include <iterator>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "nav/geometry/exact.hpp"
#include "nav/geometry/polygon.hpp"
#include "nav/map/map.hpp"
#include "nav/trajectory/log.hpp"

namespace nav::test {

/// Closed point-in-polygon by the winding number with exact orientation tests.
inline bool inside_or_on(const geometry::Polygon& poly, geometry::Vec2 p) {
  namespace exact = geometry::exact;
  int winding = 0;
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const geometry::Vec2 a = poly[i], b = poly[(i + 1) % n];
    if (exact::orientation(a, b, p) == 0 && std::min(a.x, b.x) <= p.x &&
        p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y && p.y <= std::max(a.y, b.y)) {
      return true;  // on the boundary
    }
    if (a.y <= p.y) {
      if (b.y > p.y && exact::orientation(a, b, p) > 0) ++winding;
    } else if (b.y <= p.y && exact::orientation(a, b, p) < 0) {
      --winding;
    }
  }
  return winding != 0;
}

/// Closed polygons meet (touching counts).
inline bool polygons_meet(const geometry::Polygon& r, const geometry::Polygon& o) {
  for (std::size_t i = 0; i < r.size(); ++i) {
    for (std::size_t j = 0; j < o.size(); ++j) {
      if (geometry::exact::segments_intersect(r[i], r[(i + 1) % r.size()], o[j],
                                              o[(j + 1) % o.size()])) {
        return true;
      }
    }
  }
  return inside_or_on(o, r[0]) || inside_or_on(r, o[0]);
}

/// What the true robot touches at one pose: "" for nothing, else the obstacle's name,
/// "table edge" or "opponent". The opponents are discs of opponent_radius_mm (NaN centre: none).
inline std::string touched_at(const map::Map& m, const std::string& shape_name,
                              const geometry::Pose& pose, geometry::Vec2 opponent = {NAN, NAN},
                              double opponent_radius_mm = 150.0,
                              geometry::Vec2 opponent2 = {NAN, NAN}) {
  const map::RobotShape* shape = m.robot.find_shape(shape_name);
  if (shape == nullptr) return "unknown shape '" + shape_name + "'";
  geometry::Polygon robot;
  for (geometry::Vec2 v : shape->polygon) robot.push_back(geometry::to_world(pose, v));
  for (geometry::Vec2 v : robot) {
    if (!(v.x > 0 && v.x < m.table.width_mm && v.y > 0 && v.y < m.table.height_mm)) {
      return "table edge";
    }
  }
  for (const map::Obstacle& o : m.obstacles) {
    if (polygons_meet(robot, o.polygon)) return o.name;
  }
  for (const geometry::Vec2 c : {opponent, opponent2}) {
    if (std::isfinite(c.x) && std::isfinite(c.y) &&
        (geometry::distance_to_boundary(robot, c) <= opponent_radius_mm ||
         geometry::locate(robot, c) != geometry::Side::outside)) {
      return "opponent";
    }
  }
  return "";
}

struct ContactSummary {
  int poses = 0;     ///< logged poses checked
  int contacts = 0;  ///< of them, poses where the robot touches something
  double first_t_s = NAN;
  std::string first_what;  ///< what it touched first
  geometry::Pose first_pose{NAN, NAN, NAN};
  /// At the first contact with an opponent: how fast the robot moved towards it and it towards
  /// the robot (mm/s, along the line between their centres; negative: away). Who drove into
  /// whom: an opponent that never gives way can run into a robot backing away from it. NaN
  /// when the first contact was not with an opponent.
  double robot_closing_mm_s = NAN, opponent_closing_mm_s = NAN;
};

/// Checks every logged pose of a trajectory log (read with nav::trajectory::parse_csv: the
/// true pose, the shape, the opponent's true centre); rows whose shape the map lacks (nav-sim's
/// logs have none) are skipped.
inline ContactSummary check_log_contacts(const map::Map& m, std::istream& log,
                                         double opponent_radius_mm = 150.0) {
  ContactSummary s;
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  const std::vector<trajectory::Row> rows = trajectory::parse_csv(text, "trajectory log").rows;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const trajectory::Row& r = rows[i];
    if (m.robot.find_shape(r.shape) == nullptr) continue;
    ++s.poses;
    const geometry::Vec2 opponent = r.opponent.value_or(geometry::Vec2{NAN, NAN});
    const geometry::Vec2 opponent2 = r.opponent2.value_or(geometry::Vec2{NAN, NAN});
    const std::string what =
        touched_at(m, r.shape, r.pose, opponent, opponent_radius_mm, opponent2);
    if (what.empty()) continue;
    if (s.contacts++ == 0) {
      s.first_t_s = r.t_s;
      s.first_what = what;
      s.first_pose = r.pose;
      if (what.rfind("opponent", 0) == 0 && i > 0) {
        // The nearer opponent; its velocity over the last 0.1 s of the log.
        const bool second =
            std::isfinite(opponent2.x) &&
            (!std::isfinite(opponent.x) || geometry::distance(opponent2, r.pose.position()) <
                                               geometry::distance(opponent, r.pose.position()));
        std::size_t j = i;
        while (j > 0 && r.t_s - rows[j].t_s < 0.1) --j;
        const std::optional<geometry::Vec2>& was = second ? rows[j].opponent2 : rows[j].opponent;
        const geometry::Vec2 at = second ? opponent2 : opponent;
        const geometry::Vec2 to = at - r.pose.position();
        const double d = geometry::norm(to);
        if (was && d > 0.0 && r.t_s > rows[j].t_s) {
          const geometry::Vec2 u = to * (1.0 / d);
          const double v = 0.5 * (r.v_left_mm_s + r.v_right_mm_s);
          const geometry::Vec2 robot_v{v * std::cos(r.pose.theta_rad),
                                       v * std::sin(r.pose.theta_rad)};
          const geometry::Vec2 opp_v = (at - *was) * (1.0 / (r.t_s - rows[j].t_s));
          s.robot_closing_mm_s = robot_v.x * u.x + robot_v.y * u.y;
          s.opponent_closing_mm_s = -(opp_v.x * u.x + opp_v.y * u.y);
        }
      }
    }
  }
  return s;
}

}  // namespace nav::test
