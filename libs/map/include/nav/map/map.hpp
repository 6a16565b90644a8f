#pragma once
// The table map as authored (format tablenav-map/1): what the YAML says, validated and normalised
// (polygons counter-clockwise, angles in radians, circles replaced by circumscribed polygons).

#include <optional>
#include <string>
#include <vector>

#include "nav/core/error.hpp"
#include "nav/geometry/polygon.hpp"

namespace nav::map {

inline constexpr const char* kMapFormat = "tablenav-map/1";

struct Table {
  double width_mm = 0.0;
  double height_mm = 0.0;
};

struct RobotShape {
  std::string name;
  geometry::Polygon polygon;  ///< robot frame, counter-clockwise, contains the fulcrum (origin)
  /// Radius of the circumcircle about the fulcrum: the obstacle expansion radius.
  double circumradius_mm() const { return geometry::max_vertex_distance(polygon); }
};

struct Robot {
  double wheel_base_mm = 0.0;
  double max_wheel_speed_mm_s = 0.0;
  double max_wheel_accel_mm_s2 = 0.0;
  double cycle_s = 0.0;
  std::vector<RobotShape> shapes;  ///< in file order; always contains "default"
  const RobotShape* find_shape(const std::string& name) const;
};

struct Circle {
  geometry::Vec2 center;
  double radius_mm = 0.0;
  int sides = 0;  ///< sides of the circumscribed polygon that stands for the circle
};

struct Obstacle {
  std::string name;
  geometry::Polygon polygon;     ///< world frame, counter-clockwise, simple
  std::optional<Circle> circle;  ///< set when the map gave a circle; polygon circumscribes it
  SourceLocation where;          ///< of the obstacle's entry in the map file
};

struct Goal {
  std::string name;
  geometry::Pose pose;
};

enum class SymmetryAxis { x, y };

/// "x" or "y", as written in maps and bundles.
const char* to_string(SymmetryAxis axis);

/// The mirror symmetry between the two team colours' halves of the table (Eurobot teams play
/// from opposite ends): axis x mirrors across the vertical line x = at_mm, axis y across the
/// horizontal line y = at_mm. The mirror functions are pure and allocate nothing; mirroring
/// twice gives the input back (up to rounding).
struct Symmetry {
  SymmetryAxis axis = SymmetryAxis::x;
  double at_mm = 0.0;                  ///< strictly inside the table along the axis
  std::vector<std::string> one_sided;  ///< obstacles without a mirror image, in file order

  /// axis x: (2 at - x, y); axis y: (x, 2 at - y).
  geometry::Vec2 mirror(geometry::Vec2 p) const;
  /// axis x: pi - theta; axis y: -theta; normalised to (-pi, pi].
  double mirror_heading(double theta_rad) const;
  /// The position and the heading mirrored.
  geometry::Pose mirror(const geometry::Pose& pose) const;
  bool is_one_sided(const std::string& obstacle_name) const;
};

struct Map {
  std::string name;
  Table table;
  Robot robot;
  std::vector<Obstacle> obstacles;
  std::vector<Goal> goals;
  std::optional<Symmetry> symmetry;  ///< when the map declares one (checked on loading)
  const Goal* find_goal(const std::string& name) const;
};

/// Sides of the circumscribed polygon of a circle whose overshoot (r/cos(pi/n) - r) is at most
/// max_overshoot_mm; at least 8 so small discs still look round to the planner.
int circle_sides_for_overshoot(double radius_mm, double max_overshoot_mm = 1.0);
/// The regular n-gon circumscribing the circle (its edges are tangent), counter-clockwise.
geometry::Polygon circumscribed_circle_polygon(const Circle& circle);

}  // namespace nav::map
