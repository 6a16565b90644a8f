// check_convex_partition: an exact validity check of a convex partition, used by the tests and
// by map validation. Each decision is an exact orientation or an exact area sum.

#include <algorithm>
#include <cstdio>
#include <string>

#include "decompose_internal.hpp"
#include "nav/geometry/box.hpp"
#include "nav/geometry/decompose.hpp"
#include "nav/geometry/exact.hpp"

namespace nav::geometry {
namespace {

using detail::orient_sign;

std::string point_text(Vec2 p) {
  char buffer[80];
  std::snprintf(buffer, sizeof buffer, "(%.17g, %.17g)", p.x, p.y);
  return buffer;
}

PartitionCheck fail(std::string problem) { return {false, std::move(problem)}; }

bool lexicographic_less(Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); }

// The open interiors of two boxes overlap (a box may be flat: an axis-parallel edge).
bool boxes_overlap(const Box& a, const Box& b) {
  return a.min.x < b.max.x && b.min.x < a.max.x && a.min.y < b.max.y && b.min.y < a.max.y;
}

// True when all of `points` lie on the closed right side of the line u→w.
bool all_right_of(Vec2 u, Vec2 w, std::span<const Vec2> points) {
  return std::all_of(points.begin(), points.end(),
                     [&](Vec2 x) { return orient_sign(u, w, x) <= 0; });
}

// Separating-axis test for a convex ccw polygon and a convex ccw polygon or a segment: interiors
// are disjoint iff an edge line of either separates them.
bool interiors_disjoint(std::span<const Vec2> a, std::span<const Vec2> b) {
  for (std::size_t m = 0; m < a.size(); ++m) {
    if (all_right_of(a[m], a[(m + 1) % a.size()], b)) return true;
  }
  for (std::size_t m = 0; m < b.size(); ++m) {
    if (all_right_of(b[m], b[(m + 1) % b.size()], a)) return true;
  }
  return false;
}

bool segment_misses_interior(Vec2 s, Vec2 t, std::span<const Vec2> piece) {
  const Vec2 segment[2] = {s, t};
  for (std::size_t m = 0; m < piece.size(); ++m) {
    if (all_right_of(piece[m], piece[(m + 1) % piece.size()], segment)) return true;
  }
  return all_right_of(s, t, piece) || all_right_of(t, s, piece);
}

// Same direction from a: c and d are on one ray from a (given a, c, d collinear).
bool same_ray(Vec2 a, Vec2 c, Vec2 d) {
  const auto sign = [](double x) { return (x > 0) - (x < 0); };
  return sign(c.x - a.x) == sign(d.x - a.x) && sign(c.y - a.y) == sign(d.y - a.y);
}

// Where the direction u→w lies against the interior angle of the ccw polygon at vertex m:
// +1 strictly inside, 0 along one of its edges, -1 strictly outside.
int against_angle(std::span<const Vec2> ccw, std::size_t m, Vec2 w) {
  const std::size_t n = ccw.size();
  const Vec2 u = ccw[m], p = ccw[(m + n - 1) % n], q = ccw[(m + 1) % n];
  if ((orient_sign(u, q, w) == 0 && same_ray(u, q, w)) ||
      (orient_sign(u, p, w) == 0 && same_ray(u, p, w))) {
    return 0;
  }
  if (orient_sign(p, u, q) >= 0) {
    return (orient_sign(u, q, w) > 0 && orient_sign(u, w, p) > 0) ? 1 : -1;
  }
  return (orient_sign(u, p, w) > 0 && orient_sign(u, w, q) > 0) ? -1 : 1;
}

}  // namespace

PartitionCheck check_convex_partition(std::span<const Vec2> polygon,
                                      const std::vector<Polygon>& pieces) {
  if (polygon.size() < 3 || !exact::is_simple(polygon) || exact::all_collinear(polygon)) {
    return fail("the polygon is not simple");
  }
  if (pieces.empty()) return fail("no pieces");
  Polygon ccw(polygon.begin(), polygon.end());
  // Clockwise when 0 - (its signed area) > 0, decided exactly.
  if (detail::compare_total_area(ccw, {}) > 0) std::reverse(ccw.begin(), ccw.end());
  std::vector<std::pair<Vec2, std::size_t>> sorted;
  for (std::size_t m = 0; m < ccw.size(); ++m) sorted.emplace_back(ccw[m], m);
  std::sort(sorted.begin(), sorted.end(),
            [](const auto& l, const auto& r) { return lexicographic_less(l.first, r.first); });
  const auto vertex_index = [&](Vec2 p) -> std::ptrdiff_t {
    auto it = std::lower_bound(sorted.begin(), sorted.end(), p, [](const auto& e, Vec2 x) {
      return lexicographic_less(e.first, x);
    });
    if (it == sorted.end() || !(it->first == p)) return -1;
    return static_cast<std::ptrdiff_t>(it->second);
  };

  std::vector<Box> boxes;
  for (std::size_t t = 0; t < pieces.size(); ++t) {
    const Polygon& piece = pieces[t];
    const std::string name = "piece " + std::to_string(t);
    if (piece.size() < 3) return fail(name + " has fewer than 3 vertices");
    for (Vec2 p : piece) {
      if (vertex_index(p) < 0)
        return fail(name + " vertex " + point_text(p) + " is not a polygon vertex");
    }
    const std::size_t k = piece.size();
    for (std::size_t m = 0; m < k; ++m) {
      if (orient_sign(piece[(m + k - 1) % k], piece[m], piece[(m + 1) % k]) < 0) {
        return fail(name + " is not convex (right turn at " + point_text(piece[m]) + ")");
      }
    }
    if (exact::all_collinear(piece)) return fail(name + " has no area");
    if (!exact::is_simple(piece)) return fail(name + " is not simple");
    boxes.push_back(bounding_box(piece));
    // Inside: no polygon edge meets the piece's interior, and near its first vertex the piece
    // lies in the polygon's interior angle.
    for (std::size_t m = 0; m < ccw.size(); ++m) {
      const Vec2 s = ccw[m], e = ccw[(m + 1) % ccw.size()];
      Box edge_box;
      edge_box.add(s);
      edge_box.add(e);
      if (!boxes_overlap(edge_box, boxes.back())) continue;
      if (!segment_misses_interior(s, e, piece)) {
        return fail(name + " is not inside the polygon (edge " + point_text(s) + "-" +
                    point_text(e) + " crosses it)");
      }
    }
    const std::size_t at = static_cast<std::size_t>(vertex_index(piece[0]));
    int side = against_angle(ccw, at, piece[1]);
    if (side == 0) side = against_angle(ccw, at, piece[k - 1]);
    if (side == 0) side = same_ray(ccw[at], ccw[(at + 1) % ccw.size()], piece[1]) ? 1 : -1;
    if (side < 0) return fail(name + " is outside the polygon");
  }
  for (std::size_t s = 0; s < pieces.size(); ++s) {
    for (std::size_t t = s + 1; t < pieces.size(); ++t) {
      if (!boxes_overlap(boxes[s], boxes[t])) continue;
      if (!interiors_disjoint(pieces[s], pieces[t])) {
        return fail("pieces " + std::to_string(s) + " and " + std::to_string(t) + " overlap");
      }
    }
  }
  const int area = detail::compare_total_area(ccw, pieces);
  if (area != 0) {
    double covered = 0;
    for (const Polygon& piece : pieces) covered += geometry::area(piece);
    char buffer[160];
    std::snprintf(buffer, sizeof buffer, "pieces cover %.6g mm^2 of %.6g mm^2 (%s)", covered,
                  geometry::area(ccw), area < 0 ? "a gap" : "more than the polygon");
    return fail(buffer);
  }
  return {true, {}};
}

}  // namespace nav::geometry
