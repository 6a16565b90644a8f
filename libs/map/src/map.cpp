#include "nav/map/map.hpp"

#include <cmath>
#include <numbers>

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

int circle_sides_for_overshoot(double radius_mm, double max_overshoot_mm) {
  // r / cos(pi / n) - r <= d  <=>  n >= pi / acos(r / (r + d))
  const double n = std::numbers::pi / std::acos(radius_mm / (radius_mm + max_overshoot_mm));
  return std::max(8, static_cast<int>(std::ceil(n - 1e-9)));
}

geometry::Polygon circumscribed_circle_polygon(const Circle& circle) {
  const int n = circle.sides;
  const double vertex_radius = circle.radius_mm / std::cos(std::numbers::pi / n);
  geometry::Polygon out;
  out.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    out.push_back({circle.center.x + vertex_radius * std::cos(a),
                   circle.center.y + vertex_radius * std::sin(a)});
  }
  return out;
}

}  // namespace nav::map
