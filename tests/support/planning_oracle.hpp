#pragma once
// Test oracles for nav::planning: seeded random obstacle sets and the brute-force visibility
// graph (every vertex pair whose segment enters no polygon), searched with plain Dijkstra.

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <queue>
#include <random>
#include <vector>

#include "nav/geometry/expansion.hpp"
#include "nav/geometry/polygon.hpp"
#include "nav/planning/convex_set.hpp"

namespace nav::test {

/// Random convex piece: the hull of random points in a disc.
inline geometry::Polygon random_convex(std::mt19937_64& rng, geometry::Vec2 center, double r_mm) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<geometry::Vec2> pts;
  const int n = 3 + static_cast<int>(u(rng) * 6);
  for (int i = 0; i < n; ++i) {
    const double a = u(rng) * 2 * std::numbers::pi, r = r_mm * (0.3 + 0.7 * u(rng));
    pts.push_back(center + geometry::Vec2{std::cos(a), std::sin(a)} * r);
  }
  return geometry::convex_hull(std::move(pts));
}

struct RandomTable {
  double width_mm = 1500, height_mm = 1000;
  double radius_mm = 0;
  std::vector<geometry::Polygon> pieces;         ///< not expanded, borders included
  std::vector<geometry::Polygon> circumscribed;  ///< expanded, borders included
};

/// A table with `count` random pieces (they may overlap each other and the borders), expanded
/// by a random robot radius.
inline RandomTable random_table(std::mt19937_64& rng, int count, double overshoot_mm = 1.0) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  RandomTable t;
  t.radius_mm = 40 + 80 * u(rng);
  std::vector<geometry::Polygon> pieces;
  for (int i = 0; i < count; ++i) {
    const geometry::Vec2 c{u(rng) * t.width_mm, u(rng) * t.height_mm};
    auto p = random_convex(rng, c, 40 + 160 * u(rng));
    if (p.size() >= 3 && geometry::area(p) > 100) pieces.push_back(std::move(p));
  }
  const auto expanded =
      geometry::expand_obstacles(pieces, t.width_mm, t.height_mm, t.radius_mm, overshoot_mm);
  t.pieces = pieces;
  const auto borders = geometry::table_border_obstacles(t.width_mm, t.height_mm);
  t.pieces.insert(t.pieces.end(), borders.begin(), borders.end());
  for (const auto& e : expanded) t.circumscribed.push_back(e.circumscribed);
  return t;
}

/// The full visibility graph over every polygon vertex, plus extra points.
struct VisibilityGraph {
  std::vector<geometry::Vec2> points;
  std::vector<std::vector<std::pair<int, double>>> adj;

  VisibilityGraph(const planning::ConvexSet& polygons, std::vector<geometry::Vec2> extra = {}) {
    for (int p = 0; p < polygons.size(); ++p) {
      for (auto v : polygons.vertices(p)) points.push_back(v);
    }
    points.insert(points.end(), extra.begin(), extra.end());
    adj.resize(points.size());
    std::vector<char> inside(points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
      inside[i] = polygons.point_inside_any(points[i]);
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (inside[i]) continue;
      for (std::size_t j = i + 1; j < points.size(); ++j) {
        if (inside[j] || polygons.segment_enters_any(points[i], points[j])) continue;
        const double d = distance(points[i], points[j]);
        adj[i].emplace_back(static_cast<int>(j), d);
        adj[j].emplace_back(static_cast<int>(i), d);
      }
    }
  }

  /// Adds a point connected to every point it sees; returns its index.
  int add_point(const planning::ConvexSet& polygons, geometry::Vec2 p) {
    const int id = static_cast<int>(points.size());
    points.push_back(p);
    adj.emplace_back();
    if (polygons.point_inside_any(p)) return id;
    for (int j = 0; j < id; ++j) {
      if (polygons.point_inside_any(points[static_cast<std::size_t>(j)])) continue;
      if (polygons.segment_enters_any(p, points[static_cast<std::size_t>(j)])) continue;
      const double d = distance(p, points[static_cast<std::size_t>(j)]);
      adj[static_cast<std::size_t>(id)].emplace_back(j, d);
      adj[static_cast<std::size_t>(j)].emplace_back(id, d);
    }
    return id;
  }
  void remove_last_point() {
    const int id = static_cast<int>(points.size()) - 1;
    for (auto [j, d] : adj.back()) {
      auto& a = adj[static_cast<std::size_t>(j)];
      a.erase(std::remove_if(a.begin(), a.end(), [id](auto e) { return e.first == id; }), a.end());
    }
    adj.pop_back();
    points.pop_back();
  }

  std::vector<double> dijkstra(int source) const {
    std::vector<double> d(points.size(), std::numeric_limits<double>::infinity());
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
    d[static_cast<std::size_t>(source)] = 0;
    q.emplace(0.0, source);
    while (!q.empty()) {
      auto [du, u] = q.top();
      q.pop();
      if (du > d[static_cast<std::size_t>(u)]) continue;
      for (auto [v, w] : adj[static_cast<std::size_t>(u)]) {
        if (du + w < d[static_cast<std::size_t>(v)]) {
          d[static_cast<std::size_t>(v)] = du + w;
          q.emplace(du + w, v);
        }
      }
    }
    return d;
  }
};

}  // namespace nav::test
