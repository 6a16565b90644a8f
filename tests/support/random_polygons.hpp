#pragma once
// Seeded random simple polygons for the geometry tests and benchmarks. Coordinates are integers
// on a grid (1 mm or 0.01 mm) scaled to millimetres, so degenerate configurations (collinear
// runs, diagonals along edge extensions, near-touching spikes) occur often. Every polygon is
// checked with the exact simplicity test before it is returned.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <numeric>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "nav/geometry/exact.hpp"
#include "nav/geometry/polygon.hpp"

namespace nav::test {

using Rng = std::mt19937_64;

/// Integer lattice point (grid units).
struct Lattice {
  std::int64_t x = 0, y = 0;
  bool operator==(const Lattice&) const = default;
  auto operator<=>(const Lattice&) const = default;
};

inline geometry::Polygon to_mm(const std::vector<Lattice>& points, double grid_mm) {
  geometry::Polygon out;
  out.reserve(points.size());
  for (Lattice p : points) {
    out.push_back({static_cast<double>(p.x) * grid_mm, static_cast<double>(p.y) * grid_mm});
  }
  return out;
}

inline bool is_valid_polygon(const geometry::Polygon& p) {
  return p.size() >= 3 && geometry::exact::is_simple(p) && !geometry::exact::all_collinear(p);
}

inline double uniform(Rng& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
inline int uniform_int(Rng& rng, int lo, int hi) {
  return std::uniform_int_distribution<int>(lo, hi)(rng);
}

struct StarOptions {
  int n = 20;
  double r_min_mm = 50;
  double r_max_mm = 250;
  double grid_mm = 1.0;
  int lattice_step = 1;        ///< vertices snapped to multiples of this many grid units
  double collinear_share = 0;  ///< share of edges that get extra vertices on them (exactly)
  double spike_share = 0;      ///< share of angles paired with a nearly equal one
};

/// Star-shaped polygon about the origin: sorted random angles, random radii. Collinear extra
/// vertices are lattice points on an edge, so they are exactly collinear in grid units (and in
/// millimetres on the 1 mm grid; on the 0.01 mm grid they are off by rounding, a near-collinear
/// case). Spikes are angle pairs a fraction of a degree apart.
inline geometry::Polygon random_star(Rng& rng, const StarOptions& o) {
  const double two_pi = 2 * std::numbers::pi;
  for (int attempt = 0; attempt < 1000; ++attempt) {
    int base = o.n;
    std::vector<double> angles;
    while (static_cast<int>(angles.size()) < base) {
      const double a = uniform(rng, 0, two_pi);
      angles.push_back(a);
      if (uniform(rng, 0, 1) < o.spike_share && static_cast<int>(angles.size()) < base) {
        angles.push_back(std::fmod(a + uniform(rng, 1e-4, 1e-2), two_pi));
      }
    }
    std::sort(angles.begin(), angles.end());
    const double unit = o.grid_mm * o.lattice_step;
    std::vector<Lattice> points;
    for (double a : angles) {
      const double r = uniform(rng, o.r_min_mm, o.r_max_mm);
      const Lattice p{
          static_cast<std::int64_t>(std::llround(r * std::cos(a) / unit)) * o.lattice_step,
          static_cast<std::int64_t>(std::llround(r * std::sin(a) / unit)) * o.lattice_step};
      if (points.empty() || !(points.back() == p)) points.push_back(p);
    }
    while (points.size() > 1 && points.front() == points.back()) points.pop_back();
    if (o.collinear_share > 0) {
      std::vector<Lattice> with_runs;
      for (std::size_t m = 0; m < points.size(); ++m) {
        const Lattice a = points[m], b = points[(m + 1) % points.size()];
        with_runs.push_back(a);
        const std::int64_t g = std::gcd(std::abs(b.x - a.x), std::abs(b.y - a.y));
        if (g > 1 && uniform(rng, 0, 1) < o.collinear_share) {
          const int count = uniform_int(rng, 1, static_cast<int>(std::min<std::int64_t>(g - 1, 3)));
          std::set<std::int64_t> steps;
          while (static_cast<int>(steps.size()) < count) {
            steps.insert(uniform_int(rng, 1, static_cast<int>(g - 1)));
          }
          for (std::int64_t s : steps) {
            with_runs.push_back({a.x + (b.x - a.x) / g * s, a.y + (b.y - a.y) / g * s});
          }
        }
      }
      points = std::move(with_runs);
    }
    geometry::Polygon poly = to_mm(points, o.grid_mm);
    if (is_valid_polygon(poly)) return poly;
  }
  return {{0, 0}, {10, 0}, {0, 10}};
}

/// Segments [a, b] and [c, d] share a point (exact, integer arithmetic).
inline bool segments_meet(Lattice a, Lattice b, Lattice c, Lattice d) {
  const auto orient = [](Lattice p, Lattice q, Lattice r) {
    const __int128 v = static_cast<__int128>(q.x - p.x) * (r.y - p.y) -
                       static_cast<__int128>(q.y - p.y) * (r.x - p.x);
    return (v > 0) - (v < 0);
  };
  const auto on = [](Lattice p, Lattice q, Lattice r) {  // r on [p, q], given collinear
    return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y &&
           r.y <= std::max(p.y, q.y);
  };
  const int o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return (o1 == 0 && on(a, b, c)) || (o2 == 0 && on(a, b, d)) || (o3 == 0 && on(c, d, a)) ||
         (o4 == 0 && on(c, d, b));
}

/// A polygon through random lattice points in a square, untangled by 2-opt moves (reverse the
/// chain between two crossing edges until none cross): not star-shaped in general.
inline geometry::Polygon random_two_opt(Rng& rng, int n, double extent_mm, double grid_mm) {
  const auto units = static_cast<std::int64_t>(extent_mm / grid_mm);
  for (int attempt = 0; attempt < 100; ++attempt) {
    std::set<Lattice> unique;
    std::uniform_int_distribution<std::int64_t> coordinate(0, units);
    while (static_cast<int>(unique.size()) < n) unique.insert({coordinate(rng), coordinate(rng)});
    std::vector<Lattice> p(unique.begin(), unique.end());
    std::shuffle(p.begin(), p.end(), rng);
    const int size = static_cast<int>(p.size());
    bool changed = true;
    for (int round = 0; changed && round < 50 * n; ++round) {
      changed = false;
      for (int i = 0; i < size && !changed; ++i) {
        for (int j = i + 2; j < size && !changed; ++j) {
          if (i == 0 && j == size - 1) continue;
          if (segments_meet(p[i], p[i + 1], p[j], p[(j + 1) % size])) {
            std::reverse(p.begin() + i + 1, p.begin() + j + 1);
            changed = true;
          }
        }
      }
    }
    geometry::Polygon poly = to_mm(p, grid_mm);
    if (!changed && is_valid_polygon(poly)) return poly;
  }
  return {{0, 0}, {10, 0}, {0, 10}};
}

/// An orthogonal polygon between a stepped floor and a stepped ceiling over `columns` columns:
/// many reflex vertices, straight angles and diagonals along edge extensions. With a flat floor
/// the floor keeps a vertex under every column boundary (a collinear run).
inline geometry::Polygon random_histogram(Rng& rng, int columns, bool flat_floor, double grid_mm,
                                          int unit = 1) {
  std::vector<std::int64_t> x{0};
  for (int c = 0; c < columns; ++c) x.push_back(x.back() + uniform_int(rng, 1, 4) * unit);
  std::vector<std::int64_t> top(columns), bottom(columns);
  for (int c = 0; c < columns; ++c) {
    top[c] = uniform_int(rng, 1, 6) * unit;
    bottom[c] = flat_floor ? 0 : -uniform_int(rng, 0, 5) * unit;
  }
  std::vector<Lattice> p;
  const auto add = [&](Lattice q) {
    if (p.empty() || !(p.back() == q)) p.push_back(q);
  };
  for (int c = 0; c < columns; ++c) {
    add({x[c], bottom[c]});
    add({x[c + 1], bottom[c]});
  }
  for (int c = columns - 1; c >= 0; --c) {
    add({x[c + 1], top[c]});
    add({x[c], top[c]});
  }
  while (p.size() > 1 && p.front() == p.back()) p.pop_back();
  geometry::Polygon poly = to_mm(p, grid_mm);
  if (is_valid_polygon(poly)) return poly;
  return {{0, 0}, {10, 0}, {0, 10}};
}

/// One case of the randomized decomposition suite: a polygon and how it was made.
struct RandomCase {
  geometry::Polygon polygon;
  std::string kind;
};

/// The mix the decomposition tests draw from: n = 4 … 80 (a third of the cases n ≤ 10), both
/// grids, stars, pinched stars (valleys nearly meeting at the centre), spiky stars (tips nearly
/// touching), coarse-lattice stars with collinear runs, 2-opt polygons and histograms.
inline RandomCase random_case_once(Rng& rng, int max_n) {
  const int n = uniform(rng, 0, 1) < 0.34 ? uniform_int(rng, 4, 10) : uniform_int(rng, 11, max_n);
  const double grid_mm = uniform(rng, 0, 1) < 0.5 ? 1.0 : 0.01;
  const std::string grid = grid_mm == 1.0 ? " 1mm" : " 0.01mm";
  switch (uniform_int(rng, 0, 6)) {
    case 0:
      return {random_star(rng, {n, 50, 250, grid_mm}), "star" + grid};
    case 1:
      return {random_star(rng, {n, 200, 250, grid_mm}), "star200" + grid};
    case 2:
      return {random_star(rng, {n, 0, 250, grid_mm, 1, 0, 0}), "pinched star" + grid};
    case 3:
      return {random_star(rng, {n, 20, 250, grid_mm, 1, 0, 0.4}), "spiky star" + grid};
    case 4: {
      StarOptions o{std::max(3, n * 2 / 3), 10, 60, grid_mm, grid_mm == 1.0 ? 4 : 400, 0.5, 0};
      return {random_star(rng, o), "collinear star" + grid};
    }
    case 5:
      return {random_two_opt(rng, n, 300, grid_mm), "2-opt" + grid};
    default: {
      const int columns = std::max(1, n / 4);
      const bool flat = uniform(rng, 0, 1) < 0.5;
      return {random_histogram(rng, columns, flat, grid_mm, grid_mm == 1.0 ? 10 : 1000),
              std::string(flat ? "histogram flat" : "histogram") + grid};
    }
  }
}

/// random_case_once until the polygon has at most max_n vertices (collinear runs add some).
inline RandomCase random_case(Rng& rng, int max_n = 80) {
  for (;;) {
    RandomCase c = random_case_once(rng, max_n);
    if (static_cast<int>(c.polygon.size()) <= max_n) return c;
  }
}

}  // namespace nav::test
