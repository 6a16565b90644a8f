#include "nav/map/map.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "nav/geometry/kinematics.hpp"

namespace nav::map {

const RobotShape* Robot::find_shape(const std::string& shape_name) const {
  for (const RobotShape& s : shapes) {
    if (s.name == shape_name) return &s;
  }
  return nullptr;
}

const Goal* Map::find_goal(const std::string& goal_name) const {
  for (const Goal& g : goals) {
    if (g.name == goal_name) return &g;
  }
  return nullptr;
}

const char* to_string(SymmetryAxis axis) { return axis == SymmetryAxis::x ? "x" : "y"; }

geometry::Vec2 Symmetry::mirror(geometry::Vec2 p) const {
  return axis == SymmetryAxis::x ? geometry::Vec2{2.0 * at_mm - p.x, p.y}
                                 : geometry::Vec2{p.x, 2.0 * at_mm - p.y};
}

double Symmetry::mirror_heading(double theta_rad) const {
  const double t =
      geometry::wrap_angle(axis == SymmetryAxis::x ? std::numbers::pi - theta_rad : -theta_rad);
  // wrap_angle gives [-pi, pi]; the two ends are one heading, reported as +pi.
  return t <= -std::numbers::pi ? std::numbers::pi : t;
}

geometry::Pose Symmetry::mirror(const geometry::Pose& pose) const {
  const geometry::Vec2 p = mirror(pose.position());
  return {p.x, p.y, mirror_heading(pose.theta_rad)};
}

bool Symmetry::is_one_sided(const std::string& obstacle_name) const {
  return std::find(one_sided.begin(), one_sided.end(), obstacle_name) != one_sided.end();
}

int circle_sides_for_overshoot(double radius_mm, double max_overshoot_mm) {
  // r / cos(pi / n) - r <= d  <=>  n >= pi / acos(r / (r + d))
  const double n = std::numbers::pi / std::acos(radius_mm / (radius_mm + max_overshoot_mm));
  return std::max(8, static_cast<int>(std::ceil(n - 1e-9)));
}

geometry::Polygon circumscribed_circle_polygon(const Circle& circle) {
  geometry::Polygon out(static_cast<std::size_t>(std::max(circle.sides, 0)));
  geometry::disc_polygon(circle.center, circle.radius_mm, out);
  return out;
}

}  // namespace nav::map
