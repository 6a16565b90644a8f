// The only translation unit of the predicates: CGAL headers are slow to compile, so each
// CGAL-using area of nav::geometry_exact gets one .cpp.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>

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

}  // namespace nav::geometry::exact
