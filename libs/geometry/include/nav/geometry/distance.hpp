#pragma once
// Distances between points, segments and polygons in plain double arithmetic, inline because
// the collision check's step 2 calls them per edge. Squared forms avoid the square root where
// only comparisons are needed.

#include <algorithm>
#include <cmath>
#include <span>

#include "nav/geometry/vec2.hpp"

namespace nav::geometry {

/// Squared distance from p to the segment a-b (a point when a == b).
inline double distance2_to_segment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a, ap = p - a;
  const double t = dot(ap, ab), len2 = norm2(ab);
  if (t <= 0 || len2 == 0) return norm2(ap);
  if (t >= len2) return norm2(p - b);
  const double c = cross(ab, ap);
  return c * c / len2;
}

/// Squared distance between the segments a-b and c-d: 0 when they cross; otherwise the nearest
/// pair involves an endpoint.
inline double segment_distance2(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const double o1 = orient(a, b, c), o2 = orient(a, b, d);
  const double o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) {
    return 0.0;
  }
  return std::min(std::min(distance2_to_segment(a, c, d), distance2_to_segment(b, c, d)),
                  std::min(distance2_to_segment(c, a, b), distance2_to_segment(d, a, b)));
}

/// Distance between the boundaries of two closed polygons, 0 when they touch, cross or one
/// contains the other.
double polygon_distance(std::span<const Vec2> p, std::span<const Vec2> q);

}  // namespace nav::geometry
