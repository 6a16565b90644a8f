// The decomposition's only CGAL translation unit: the reference partitions and exact areas.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Exact_rational.h>
#include <CGAL/Partition_traits_2.h>
#include <CGAL/partition_2.h>

#include <iterator>
#include <list>

#include "decompose_internal.hpp"
#include "nav/core/error.hpp"

namespace nav::geometry::detail {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Traits = CGAL::Partition_traits_2<K>;

std::vector<Traits::Point_2> to_cgal(std::span<const Vec2> polygon) {
  std::vector<Traits::Point_2> points;
  points.reserve(polygon.size());
  for (Vec2 p : polygon) points.emplace_back(p.x, p.y);
  return points;
}

std::vector<Polygon> from_cgal(const std::list<Traits::Polygon_2>& partition) {
  std::vector<Polygon> pieces;
  pieces.reserve(partition.size());
  for (const auto& cgal_piece : partition) {
    Polygon& piece = pieces.emplace_back();
    for (auto it = cgal_piece.vertices_begin(); it != cgal_piece.vertices_end(); ++it) {
      piece.push_back({it->x(), it->y()});
    }
  }
  return pieces;
}

CGAL::Exact_rational twice_signed_area(std::span<const Vec2> polygon) {
  CGAL::Exact_rational sum = 0;
  const std::size_t n = polygon.size();
  for (std::size_t m = 0; m < n; ++m) {
    const Vec2 p = polygon[m], q = polygon[(m + 1) % n];
    sum += CGAL::Exact_rational(p.x) * CGAL::Exact_rational(q.y) -
           CGAL::Exact_rational(q.x) * CGAL::Exact_rational(p.y);
  }
  return sum;
}

// CGAL checks its pre- and postconditions unless NDEBUG; a failed one (seen on inputs with
// collinear vertices) becomes nav::Error.
template <class Partition>
std::vector<Polygon> run_cgal(std::span<const Vec2> ccw, const char* name, Partition partition) {
  const std::vector<Traits::Point_2> points = to_cgal(ccw);
  std::list<Traits::Polygon_2> pieces;
  try {
    partition(points.begin(), points.end(), std::back_inserter(pieces), Traits());
  } catch (const CGAL::Failure_exception& e) {
    throw Error(std::string("decompose_convex: ") + name + " failed: " + e.expression());
  }
  return from_cgal(pieces);
}

}  // namespace

std::vector<Polygon> cgal_optimal_partition(std::span<const Vec2> ccw) {
  return run_cgal(ccw, "cgal-optimal", [](auto first, auto beyond, auto out, const Traits& t) {
    CGAL::optimal_convex_partition_2(first, beyond, out, t);
  });
}

std::vector<Polygon> cgal_hertel_mehlhorn(std::span<const Vec2> ccw) {
  return run_cgal(ccw, "hertel-mehlhorn", [](auto first, auto beyond, auto out, const Traits& t) {
    CGAL::approx_convex_partition_2(first, beyond, out, t);
  });
}

int compare_total_area(std::span<const Vec2> polygon, const std::vector<Polygon>& pieces) {
  CGAL::Exact_rational total = 0;
  for (const Polygon& piece : pieces) total += twice_signed_area(piece);
  return CGAL::sign(total - twice_signed_area(polygon));
}

}  // namespace nav::geometry::detail
