#pragma once
// The tables nav-soak and nav-dock-soak drive on: every bundled map and a pool of seeded random
// tables, built into bundles once (docs/testing.md).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "nav/geometry/box.hpp"
#include "nav/map/build.hpp"
#include "nav/map/load.hpp"
#include "nav/planning/artefacts.hpp"
#include "nav/planning/tangent_graph.hpp"
#include "random_polygons.hpp"
#include "test_support.hpp"

namespace nav::soak {

using geometry::Polygon;
using geometry::Vec2;
using Rng = std::mt19937_64;

inline std::uint64_t mix(std::uint64_t x) {  // splitmix64: independent streams per run
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// One table the runs drive on: the bundle (graphs, no NF grids: goals are coordinates, nav-run
// computes their NF at start-up within a corridor) and what the sampling needs.
struct World {
  std::string name;
  std::string yaml;  ///< the map's text (written beside a run's log)
  nav::map::Bundle bundle;
  std::unique_ptr<nav::planning::TangentGraph> graph;
  double radius_mm = 0.0;  ///< default shape's circumcircle
};

inline std::unique_ptr<World> make_world(const std::string& name, nav::map::Map map,
                                         const std::string& source, const std::string& bytes) {
  auto w = std::make_unique<World>();
  w->name = name;
  w->yaml = bytes;
  map.goals.clear();  // no NF grids to build: the soak's goals are coordinates
  w->bundle = nav::map::build_bundle(map, source, bytes);
  nav::planning::add_planning_artefacts(w->bundle);
  w->graph = std::make_unique<nav::planning::TangentGraph>(
      nav::planning::load_tangent_graph(w->bundle, "default"));
  w->radius_mm = w->bundle.find_shape("default")->radius_mm;
  return w;
}

// A random table: the Eurobot robot, 4-9 obstacles (star-shaped polygons, often concave, and
// discs) anywhere inside the table, touching or overlapping each other or the edges.
inline std::string random_table_yaml(Rng& rng, int index) {
  std::ostringstream y;
  y << "format: tablenav-map/1\nname: random-" << index << "\n"
    << "table: {width_mm: 3000, height_mm: 2000}\n"
    << "robot:\n  wheel_base_mm: 260\n  max_wheel_speed_mm_s: 800\n"
    << "  max_wheel_accel_mm_s2: 1500\n  cycle_s: 0.02\n"
    << "  shapes:\n    default: [[-100, -140], [140, -140], [140, 140], [-100, 140]]\n"
    << "obstacles:\n";
  const int count = nav::test::uniform_int(rng, 4, 9);
  for (int k = 0; k < count; ++k) {
    if (nav::test::uniform(rng, 0, 1) < 0.3) {
      const double r = std::round(nav::test::uniform(rng, 40, 150));
      const double cx = std::round(nav::test::uniform(rng, r, 3000 - r));
      const double cy = std::round(nav::test::uniform(rng, r, 2000 - r));
      y << "  - {name: disc" << k << ", circle: {center: [" << cx << ", " << cy
        << "], radius_mm: " << r << "}}\n";
      continue;
    }
    nav::test::StarOptions so;
    so.n = nav::test::uniform_int(rng, 3, 9);
    so.r_min_mm = 60;
    so.r_max_mm = nav::test::uniform(rng, 120, 380);
    so.lattice_step = 5;
    const Polygon star = nav::test::random_star(rng, so);
    nav::geometry::Box box;
    for (Vec2 v : star) box.add(v);
    // Anywhere the whole polygon fits (it may touch an edge).
    const double dx = std::round(nav::test::uniform(rng, -box.min.x, 3000 - box.max.x));
    const double dy = std::round(nav::test::uniform(rng, -box.min.y, 2000 - box.max.y));
    y << "  - {name: block" << k << ", polygon: [";
    for (std::size_t i = 0; i < star.size(); ++i) {
      y << (i ? ", " : "") << "[" << star[i].x + dx << ", " << star[i].y + dy << "]";
    }
    y << "]}\n";
  }
  return y.str();
}

// Distance from p to the nearest obstacle or table edge (negative inside an obstacle).
inline double clearance_mm(const nav::map::Map& m, Vec2 p) {
  double best = std::min({p.x, p.y, m.table.width_mm - p.x, m.table.height_mm - p.y});
  for (const nav::map::Obstacle& o : m.obstacles) {
    const double d = nav::geometry::distance_to_boundary(o.polygon, p);
    if (nav::geometry::locate(o.polygon, p) != nav::geometry::Side::outside) return -d;
    best = std::min(best, d);
  }
  return best;
}

// A point at least `clearance` from every obstacle and the table's edges.
inline std::optional<Vec2> free_point(Rng& rng, const World& w, double clearance) {
  const nav::map::Map& m = w.bundle.map;
  for (int attempt = 0; attempt < 2000; ++attempt) {
    const Vec2 p{nav::test::uniform(rng, 0, m.table.width_mm),
                 nav::test::uniform(rng, 0, m.table.height_mm)};
    if (clearance_mm(m, p) >= clearance) return p;
  }
  return std::nullopt;
}

// Every map in maps_dir (sorted by name) and `tables` random tables drawn from `seed`. Throws
// nav::Error for a map that does not load.
inline void load_worlds(const std::string& maps_dir, int tables, std::uint64_t seed,
                        std::vector<std::unique_ptr<World>>& bundled,
                        std::vector<std::unique_ptr<World>>& random_tables) {
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(maps_dir)) {
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    bundled.push_back(make_world(f.stem().string(), map::load_map_file(f.string()), f.string(),
                                 test::read_file(f)));
  }
  Rng table_rng(mix(seed ^ 0x7AB1E5ULL));
  for (int k = 0; k < tables; ++k) {
    const std::string yaml = random_table_yaml(table_rng, k);
    const std::string name = "random-" + std::to_string(k);
    random_tables.push_back(
        make_world(name, map::load_map_string(yaml, name + ".yaml"), name + ".yaml", yaml));
  }
}

}  // namespace nav::soak
