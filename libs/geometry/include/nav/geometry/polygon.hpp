#pragma once
// Simple polygons as vertex lists (no repeated closing vertex). Unless a function says otherwise,
// polygons handed between tablenav components are simple and counter-clockwise.
// Double arithmetic: fine for measurements and the runtime; decisions that must never be wrong
// (simplicity, convexity of decomposition output) use nav/geometry/exact.hpp.

#include <span>
#include <vector>

#include "nav/geometry/vec2.hpp"

namespace nav::geometry {

using Polygon = std::vector<Vec2>;

/// Signed area, > 0 for counter-clockwise vertex order.
double signed_area(std::span<const Vec2> polygon);
inline double area(std::span<const Vec2> polygon) {
  const double a = signed_area(polygon);
  return a < 0 ? -a : a;
}
/// Reverses the vertex order in place if the polygon is clockwise.
void make_counter_clockwise(Polygon& polygon);
/// Indices of reflex vertices (interior angle > 180°) of a counter-clockwise polygon.
std::vector<int> reflex_vertices(std::span<const Vec2> ccw_polygon);
/// True when every turn of the counter-clockwise polygon is a left turn or straight.
bool is_convex(std::span<const Vec2> ccw_polygon);

enum class Side { inside = 0, boundary = 1, outside = 2 };
/// Point location against a simple polygon of either orientation; `boundary` within tol_mm.
Side locate(std::span<const Vec2> polygon, Vec2 p, double tol_mm = 1e-9);
/// Distance from p to the segment ab.
double distance_to_segment(Vec2 p, Vec2 a, Vec2 b);
/// Distance from p to the polygon's boundary.
double distance_to_boundary(std::span<const Vec2> polygon, Vec2 p);
/// Largest distance from `center` to a vertex: the circumcircle radius of a robot shape about
/// its fulcrum when center is the origin.
double max_vertex_distance(std::span<const Vec2> polygon, Vec2 center = {});
/// Convex hull of the points (Andrew's monotone chain), counter-clockwise from the point of
/// least x (then least y). Points on a hull edge, or turning by less than 1e-6 mm^2, are left
/// out; fewer than 3 points come back sorted.
Polygon convex_hull(std::vector<Vec2> points);

/// The counter-clockwise polygon moved outwards by margin_mm: each edge offset along its normal,
/// neighbours meeting where their offset lines intersect (a mitre), so every point of the result
/// is at least margin_mm outside the original's edges. The safety margin of the robot outline.
Polygon offset_polygon(std::span<const Vec2> ccw_polygon, double margin_mm);

/// The regular polygon of out.size() vertices (counter-clockwise, the first at angle 0) that
/// circumscribes the disc of radius_mm about center: the disc lies inside it, touching every
/// edge. Writes into `out`, no allocation (opponents in the control cycle, circle obstacles).
void disc_polygon(Vec2 center, double radius_mm, std::span<Vec2> out);

}  // namespace nav::geometry
