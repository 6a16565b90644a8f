#pragma once
// Private to nav::geometry_exact's decomposition: a fast exact orientation test and the entry
// points of the CGAL translation unit (kept apart because CGAL headers are slow to compile).

#include <cmath>
#include <span>
#include <vector>

#include "nav/geometry/exact.hpp"
#include "nav/geometry/polygon.hpp"

namespace nav::geometry::detail {

/// Exact sign of the orientation of (a, b, c). A double evaluation decides when Shewchuk's error
/// bound (orient2d, stage A) proves its sign, or when the products are exact (integer
/// coordinates, as on a 1 mm grid); otherwise CGAL's exact predicate decides. Assumes no
/// underflow (coordinate differences are 0 or far above 1e-150 mm).
inline int orient_sign(Vec2 a, Vec2 b, Vec2 c) {
  const double acx = a.x - c.x, bcx = b.x - c.x, acy = a.y - c.y, bcy = b.y - c.y;
  const double left = acx * bcy, right = acy * bcx;
  const double det = left - right;
  double sum;
  if (left > 0) {
    if (right <= 0) return 1;
    sum = left + right;
  } else if (left < 0) {
    if (right >= 0) return -1;
    sum = -left - right;
  } else {
    // An exact zero product means an exactly zero difference; the sign is the other product's.
    return right > 0 ? -1 : (right < 0 ? 1 : 0);
  }
  constexpr double eps = 0x1p-53;
  constexpr double bound_a = (3.0 + 16.0 * eps) * eps;
  const double bound = bound_a * sum;
  if (det > bound) return 1;
  if (-det > bound) return -1;
  // Integer coordinates with products below 2^52: every operation above was exact.
  constexpr double exact_limit = 0x1p52;
  const auto integral = [](double v) { return v == std::trunc(v) && std::fabs(v) < 0x1p50; };
  if (sum < exact_limit && integral(a.x) && integral(a.y) && integral(b.x) && integral(b.y) &&
      integral(c.x) && integral(c.y)) {
    return det > 0 ? 1 : (det < 0 ? -1 : 0);
  }
  return exact::orientation(a, b, c);
}

/// True when c lies strictly inside the segment ab, given that a, b, c are collinear (exact:
/// coordinate comparisons only).
inline bool strictly_between_collinear(Vec2 a, Vec2 b, Vec2 c) {
  if (a.x != b.x) return (a.x < c.x && c.x < b.x) || (b.x < c.x && c.x < a.x);
  return (a.y < c.y && c.y < b.y) || (b.y < c.y && c.y < a.y);
}

/// Keil-Snoeyink minimum convex decomposition of a simple counter-clockwise polygon that is not
/// convex. Pieces are lists of indices into `ccw`.
std::vector<std::vector<int>> keil_snoeyink(std::span<const Vec2> ccw);

// --- decompose_cgal.cpp (the only CGAL translation unit of the decomposition) ---
std::vector<Polygon> cgal_optimal_partition(std::span<const Vec2> ccw);
std::vector<Polygon> cgal_hertel_mehlhorn(std::span<const Vec2> ccw);
/// Exact sign of (sum of the pieces' signed areas) - (the polygon's signed area).
int compare_total_area(std::span<const Vec2> polygon, const std::vector<Polygon>& pieces);

}  // namespace nav::geometry::detail
