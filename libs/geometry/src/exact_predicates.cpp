// The only translation unit of the predicates: CGAL headers are slow to compile, so each
// CGAL-using area of nav::geometry_exact gets one .cpp.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>

#include <algorithm>
#include <vector>

#include "nav/geometry/exact.hpp"

namespace nav::geometry::exact {
namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
K::Point_2 to_cgal(Vec2 v) { return {v.x, v.y}; }
}  // namespace

int orientation(Vec2 a, Vec2 b, Vec2 c) {
  return static_cast<int>(CGAL::orientation(to_cgal(a), to_cgal(b), to_cgal(c)));
}

bool is_simple(std::span<const Vec2> polygon) {
  if (polygon.size() < 3) return false;
  std::vector<K::Point_2> pts;
  pts.reserve(polygon.size());
  for (Vec2 v : polygon) pts.push_back(to_cgal(v));
  return CGAL::is_simple_2(pts.begin(), pts.end(), K());
}

bool all_collinear(std::span<const Vec2> polygon) {
  const std::size_t n = polygon.size();
  if (n < 3) return true;
  // Find a second point distinct from the first, then test every point against that line.
  std::size_t j = 1;
  while (j < n && polygon[j] == polygon[0]) ++j;
  if (j == n) return true;
  for (std::size_t i = 1; i < n; ++i) {
    if (orientation(polygon[0], polygon[j], polygon[i]) != 0) return false;
  }
  return true;
}

namespace {
// c lies on the closed segment ab, given that a, b, c are collinear.
bool on_collinear_segment(Vec2 a, Vec2 b, Vec2 c) {
  return std::min(a.x, b.x) <= c.x && c.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= c.y &&
         c.y <= std::max(a.y, b.y);
}
}  // namespace

bool segments_intersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const int o1 = orientation(a, b, c), o2 = orientation(a, b, d);
  const int o3 = orientation(c, d, a), o4 = orientation(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;  // proper crossing
  // Otherwise they can only meet at an endpoint that lies on the other segment.
  if (o1 == 0 && on_collinear_segment(a, b, c)) return true;
  if (o2 == 0 && on_collinear_segment(a, b, d)) return true;
  if (o3 == 0 && on_collinear_segment(c, d, a)) return true;
  if (o4 == 0 && on_collinear_segment(c, d, b)) return true;
  return false;
}

std::optional<std::pair<int, int>> first_edge_contact(std::span<const Vec2> p) {
  const int n = static_cast<int>(p.size());
  const auto at = [&](int i) { return p[static_cast<std::size_t>(i % n)]; };
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const bool adjacent_after = j == i + 1;             // edge j starts where edge i ends
      const bool adjacent_before = i == 0 && j == n - 1;  // edge j ends where edge i starts
      if (adjacent_after || adjacent_before) {
        // Adjacent edges share one vertex; they break simplicity only by folding back.
        const Vec2 shared = adjacent_after ? at(j) : at(i);
        const Vec2 u = adjacent_after ? at(i) : at(i + 1);
        const Vec2 w = adjacent_after ? at(j + 1) : at(j);
        const Vec2 du = u - shared, dw = w - shared;
        if (orientation(u, shared, w) == 0 && du.x * dw.x + du.y * dw.y > 0) return {{i, j}};
        continue;
      }
      if (segments_intersect(at(i), at(i + 1), at(j), at(j + 1))) return {{i, j}};
    }
  }
  return std::nullopt;
}

}  // namespace nav::geometry::exact
