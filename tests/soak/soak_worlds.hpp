#pragma once
// The tables nav-soak and nav-dock-soak drive on: every bundled map and a pool of seeded random
// tables, built into bundles once (docs/testing.md).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <numbers>
#include <optional>
#include <random>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "nav/core/error.hpp"
#include "nav/geometry/box.hpp"
#include "nav/map/build.hpp"
#include "nav/map/load.hpp"
#include "nav/planning/artefacts.hpp"
#include "nav/planning/path_planner.hpp"
#include "nav/planning/tangent_graph.hpp"
#include "nav/run/mission.hpp"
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

// An opponent patrolling the table at its own pace through 2-3 waypoints and back (a disc of
// 150 mm), never closer to the robot's start or goal than it takes to pass the robot there, and
// never through an obstacle; it waits at its first waypoint until start_s. It gives way (stands
// while its next step would come closer than 100 mm beyond touching the robot's circumcircle),
// unless the run makes it one that never does: then the robot has to keep out of its predicted
// way (docs/testing.md has the numbers).
inline std::optional<nav::run::OpponentScript> random_opponent(Rng& rng, const World& w, Vec2 start,
                                                               Vec2 goal, double accel_mm_s2) {
  nav::run::OpponentScript o;
  o.radius_mm = 150.0;
  o.speed_mm_s = nav::test::uniform(rng, 150, 350);
  o.start_s = nav::test::uniform(rng, 0.0, 2.0);
  o.loop = true;
  o.accel_mm_s2 = accel_mm_s2;
  o.give_way_mm = o.radius_mm + w.radius_mm + 100.0;
  const double keep_off = o.radius_mm + w.radius_mm + 150.0;
  const auto ok = [&](Vec2 p) {
    return clearance_mm(w.bundle.map, p) >= o.radius_mm + 10.0 &&
           nav::geometry::distance(p, start) >= keep_off &&
           nav::geometry::distance(p, goal) >= keep_off;
  };
  const int legs = nav::test::uniform_int(rng, 2, 3);
  for (int attempt = 0; attempt < 200 && static_cast<int>(o.waypoints.size()) <= legs; ++attempt) {
    const Vec2 p{nav::test::uniform(rng, 0, 3000), nav::test::uniform(rng, 0, 2000)};
    if (!ok(p)) continue;
    const auto clear = [&](Vec2 a, Vec2 b) {
      const int steps = static_cast<int>(nav::geometry::distance(a, b) / 20.0) + 1;
      for (int k = 1; k <= steps; ++k) {
        if (!ok(a + (b - a) * (double(k) / steps))) return false;
      }
      return true;
    };
    if (!o.waypoints.empty() && !clear(o.waypoints.back(), p)) continue;
    const bool last = static_cast<int>(o.waypoints.size()) == legs;
    if (last && !clear(p, o.waypoints.front())) continue;  // and back to the first
    o.waypoints.push_back(p);
  }
  if (o.waypoints.size() < 2) return std::nullopt;
  return o;
}

// Whether the opponents' routes cross every way from start to goal: no path avoids the whole
// strips their discs sweep (one capsule per leg of each loop, vertices on the disc's radius, so
// the strip is if anything slightly thin; two opponents together may close what neither does
// alone). Independent of the controller: a run counts as blocked by the opponents only when
// this holds, not merely because the robot waited.
inline bool route_cuts_every_path(const World& w,
                                  std::span<const nav::run::OpponentScript> opponents, Vec2 start,
                                  Vec2 goal) {
  constexpr int kArcSteps = 12;  // per half circle
  std::vector<Polygon> capsules;
  for (const nav::run::OpponentScript& o : opponents) {
    const std::size_t n = o.waypoints.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 a = o.waypoints[i], b = o.waypoints[(i + 1) % n];
      if (!o.loop && i + 1 == n) break;  // not back to the first
      if (a == b) continue;              // the neighbouring legs' capsules cover the point
      const double heading = std::atan2(b.y - a.y, b.x - a.x);
      Polygon c;
      for (int k = 0; k <= kArcSteps; ++k) {  // round b, then round a: counter-clockwise
        const double t = heading - std::numbers::pi / 2 + std::numbers::pi * k / kArcSteps;
        c.push_back(b + Vec2{std::cos(t), std::sin(t)} * o.radius_mm);
      }
      for (int k = 0; k <= kArcSteps; ++k) {
        const double t = heading + std::numbers::pi / 2 + std::numbers::pi * k / kArcSteps;
        c.push_back(a + Vec2{std::cos(t), std::sin(t)} * o.radius_mm);
      }
      capsules.push_back(std::move(c));
    }
  }
  if (capsules.empty()) return false;
  std::vector<nav::planning::MovingObstacle> obstacles;
  for (const Polygon& c : capsules) obstacles.push_back({c.front(), 0.0, c});
  nav::planning::PlannerOptions options;
  options.max_moving_obstacles = static_cast<int>(obstacles.size());
  options.max_moving_vertices = 4 * (kArcSteps + 1);
  nav::planning::PathPlanner planner(*w.graph, w.radius_mm, options);
  if (!planner.set_moving_obstacles(obstacles)) {
    throw nav::Error("soak: the opponent's route does not fit the planner");
  }
  return !planner.plan(start, goal);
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
