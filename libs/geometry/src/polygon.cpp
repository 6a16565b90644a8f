#include "nav/geometry/polygon.hpp"

#include <algorithm>
#include <cmath>

namespace nav::geometry {

double signed_area(std::span<const Vec2> polygon) {
  const std::size_t n = polygon.size();
  double twice = 0.0;
  for (std::size_t i = 0; i < n; ++i) twice += cross(polygon[i], polygon[(i + 1) % n]);
  return 0.5 * twice;
}

void make_counter_clockwise(Polygon& polygon) {
  if (signed_area(polygon) < 0) std::reverse(polygon.begin(), polygon.end());
}

std::vector<int> reflex_vertices(std::span<const Vec2> p) {
  std::vector<int> out;
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (orient(p[(i + n - 1) % n], p[i], p[(i + 1) % n]) < 0) out.push_back(static_cast<int>(i));
  }
  return out;
}

bool is_convex(std::span<const Vec2> p) {
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (orient(p[(i + n - 1) % n], p[i], p[(i + 1) % n]) < 0) return false;
  }
  return true;
}

double distance_to_segment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double len2 = norm2(ab);
  double t = len2 > 0 ? dot(p - a, ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return distance(p, a + ab * t);
}

double distance_to_boundary(std::span<const Vec2> polygon, Vec2 p) {
  double best = INFINITY;
  const std::size_t n = polygon.size();
  for (std::size_t i = 0; i < n; ++i) {
    best = std::min(best, distance_to_segment(p, polygon[i], polygon[(i + 1) % n]));
  }
  return best;
}

Side locate(std::span<const Vec2> polygon, Vec2 p, double tol_mm) {
  if (distance_to_boundary(polygon, p) <= tol_mm) return Side::boundary;
  // Crossing number with the half-open rule, so a ray through a vertex counts once.
  bool inside = false;
  const std::size_t n = polygon.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2 a = polygon[i], b = polygon[j];
    if ((a.y > p.y) != (b.y > p.y)) {
      const double x_at = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
      if (p.x < x_at) inside = !inside;
    }
  }
  return inside ? Side::inside : Side::outside;
}

double max_vertex_distance(std::span<const Vec2> polygon, Vec2 center) {
  double best = 0.0;
  for (Vec2 v : polygon) best = std::max(best, distance(v, center));
  return best;
}

Polygon convex_hull(std::vector<Vec2> points) {
  std::sort(points.begin(), points.end(),
            [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  if (points.size() < 3) return points;
  Polygon hull;
  // Lower chain left to right, then upper chain right to left; each drops its last point (the
  // other chain's first).
  for (int pass = 0; pass < 2; ++pass) {
    const std::size_t base = hull.size();
    for (const Vec2 p : points) {
      while (hull.size() >= base + 2 && orient(hull[hull.size() - 2], hull.back(), p) <= 1e-6) {
        hull.pop_back();
      }
      hull.push_back(p);
    }
    hull.pop_back();
    std::reverse(points.begin(), points.end());
  }
  return hull;
}

}  // namespace nav::geometry
