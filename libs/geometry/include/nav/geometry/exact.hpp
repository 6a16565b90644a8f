#pragma once
// Exact geometric predicates (CGAL's Exact_predicates_inexact_constructions_kernel behind a plain
// interface). Part of nav::geometry_exact, the offline half of the geometry library: map
// validation, decomposition and test oracles link it; the runtime libraries never do.

#include <optional>
#include <span>
#include <utility>

#include "nav/geometry/vec2.hpp"

namespace nav::geometry::exact {

/// Sign of the orientation of (a, b, c), exactly: +1 left turn, -1 right turn, 0 collinear.
int orientation(Vec2 a, Vec2 b, Vec2 c);
/// True when the closed polygon has no two non-adjacent edges that meet, and adjacent edges
/// meet only at their shared vertex (CGAL::is_simple_2).
bool is_simple(std::span<const Vec2> polygon);
/// True when all vertices lie on one line.
bool all_collinear(std::span<const Vec2> polygon);
/// True when the closed segments ab and cd share a point.
bool segments_intersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d);
/// The first pair of edges (i < j; edge i runs from vertex i to i+1) that makes the polygon
/// non-simple: non-adjacent edges that meet, or adjacent edges that fold back on each other.
/// For messages; nullopt for a simple polygon.
std::optional<std::pair<int, int>> first_edge_contact(std::span<const Vec2> polygon);

}  // namespace nav::geometry::exact
