// decompose_convex: input checks, orientation, dispatch to the methods.

#include "nav/geometry/decompose.hpp"

#include <algorithm>
#include <cmath>

#include "decompose_internal.hpp"
#include "nav/core/error.hpp"
#include "nav/geometry/exact.hpp"

namespace nav::geometry {
namespace {

// Exact orientation of a simple polygon: the turn at its lexicographically smallest vertex, which
// is never a straight angle.
bool is_clockwise(std::span<const Vec2> polygon) {
  const std::size_t n = polygon.size();
  std::size_t low = 0;
  for (std::size_t m = 1; m < n; ++m) {
    const Vec2 p = polygon[m], q = polygon[low];
    if (p.x < q.x || (p.x == q.x && p.y < q.y)) low = m;
  }
  return detail::orient_sign(polygon[(low + n - 1) % n], polygon[low], polygon[(low + 1) % n]) < 0;
}

}  // namespace

const char* to_string(DecompositionMethod method) {
  switch (method) {
    case DecompositionMethod::keil_snoeyink:
      return "keil-snoeyink";
    case DecompositionMethod::cgal_optimal:
      return "cgal-optimal";
    case DecompositionMethod::hertel_mehlhorn:
      return "hertel-mehlhorn";
  }
  return "unknown";
}

std::optional<DecompositionMethod> parse_decomposition_method(std::string_view name) {
  for (auto m : {DecompositionMethod::keil_snoeyink, DecompositionMethod::cgal_optimal,
                 DecompositionMethod::hertel_mehlhorn}) {
    if (name == to_string(m)) return m;
  }
  return std::nullopt;
}

std::vector<Polygon> decompose_convex(std::span<const Vec2> simple_polygon,
                                      DecompositionMethod method) {
  if (simple_polygon.size() < 3) throw Error("decompose_convex: fewer than 3 vertices");
  for (Vec2 p : simple_polygon) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      throw Error("decompose_convex: non-finite coordinate");
    }
  }
  if (!exact::is_simple(simple_polygon)) throw Error("decompose_convex: polygon is not simple");
  if (exact::all_collinear(simple_polygon)) throw Error("decompose_convex: polygon has no area");

  Polygon ccw(simple_polygon.begin(), simple_polygon.end());
  if (is_clockwise(ccw)) std::reverse(ccw.begin(), ccw.end());

  switch (method) {
    case DecompositionMethod::cgal_optimal:
      return detail::cgal_optimal_partition(ccw);
    case DecompositionMethod::hertel_mehlhorn:
      return detail::cgal_hertel_mehlhorn(ccw);
    case DecompositionMethod::keil_snoeyink:
      break;
  }
  std::vector<Polygon> pieces;
  for (const std::vector<int>& indices : detail::keil_snoeyink(ccw)) {
    Polygon& piece = pieces.emplace_back();
    piece.reserve(indices.size());
    for (int m : indices) piece.push_back(ccw[m]);
  }
  return pieces;
}

}  // namespace nav::geometry
