#include "nav/geometry/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "nav/geometry/distance.hpp"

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

Polygon offset_polygon(std::span<const Vec2> p, double margin_mm) {
  const std::size_t n = p.size();
  Polygon out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = p[(i + n - 1) % n], b = p[i], c = p[(i + 1) % n];
    const Vec2 u = (b - a) / norm(b - a), w = (c - b) / norm(c - b);
    const Vec2 nu{u.y, -u.x}, nw{w.y, -w.x};  // outward normals of a ccw polygon
    const double denom = 1.0 + dot(nu, nw);
    out[i] = denom > 1e-9 ? b + (nu + nw) * (margin_mm / denom) : b + nu * margin_mm;
  }
  return out;
}

void disc_polygon(Vec2 center, double radius_mm, std::span<Vec2> out) {
  const std::size_t n = out.size();
  if (n < 3) return;
  const double vertex_radius = radius_mm / std::cos(std::numbers::pi / static_cast<double>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    out[i] = {center.x + vertex_radius * std::cos(a), center.y + vertex_radius * std::sin(a)};
  }
}

double polygon_distance(std::span<const Vec2> p, std::span<const Vec2> q) {
  if (p.empty() || q.empty()) return std::numeric_limits<double>::infinity();
  // Containment without edge contact: one polygon inside the other.
  if (locate(q, p[0]) != Side::outside || locate(p, q[0]) != Side::outside) return 0.0;
  double best2 = std::numeric_limits<double>::infinity();
  const std::size_t n = p.size(), m = q.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < m; ++j) {
      best2 = std::min(best2, segment_distance2(p[i], p[(i + 1) % n], q[j], q[(j + 1) % m]));
    }
  }
  return std::sqrt(best2);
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
