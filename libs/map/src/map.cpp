#include "nav/map/map.hpp"

#include <algorithm>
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
  geometry::Polygon out(static_cast<std::size_t>(std::max(circle.sides, 0)));
  geometry::disc_polygon(circle.center, circle.radius_mm, out);
  return out;
}

}  // namespace nav::map
