// nav::planning: tangent graph and queries against the brute-force visibility graph, moving
// obstacles, starts inside obstacles, NF grids against exact geodesic distances.

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <random>

#include "nav/planning/goal_nav_function.hpp"
#include "nav/planning/planning.hpp"
#include "planning_oracle.hpp"
#include "test_support.hpp"

using namespace nav;
using geometry::Polygon;
using geometry::Vec2;
using planning::PathPlanner;
using planning::PathStatus;

// The per-cycle paths must not allocate.
#include "alloc_counter.hpp"

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Vec2 random_point(std::mt19937_64& rng, double w, double h) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  return {u(rng) * w, u(rng) * h};
}

void expect_path_clear(const planning::ConvexSet& polygons, const planning::PathResult& r) {
  for (std::size_t k = 0; k + 1 < r.waypoints.size(); ++k) {
    const bool first = k == 0 && r.start_moved;
    const bool last = k + 2 == r.waypoints.size() && r.goal_moved;
    if (first || last) continue;  // the straight moves out of (into) an obstacle
    EXPECT_FALSE(polygons.segment_enters_any(r.waypoints[k], r.waypoints[k + 1]))
        << "segment " << k << " enters a polygon";
  }
}

double path_length(std::span<const Vec2> w) {
  double len = 0;
  for (std::size_t k = 0; k + 1 < w.size(); ++k) len += distance(w[k], w[k + 1]);
  return len;
}

TEST(ConvexSet, TouchingAndRunningAlongAreNotEntering) {
  const std::vector<Polygon> square = {{{0, 0}, {10, 0}, {10, 10}, {0, 10}}};
  const planning::ConvexSet s(square);
  EXPECT_FALSE(s.segment_enters_any({-5, 0}, {15, 0}));           // along a side
  EXPECT_FALSE(s.segment_enters_any({-5, -5}, {0, 0}));           // ends at a vertex
  EXPECT_FALSE(s.segment_enters_any({-5, 5}, {5, -5}));           // touches the corner only
  EXPECT_FALSE(s.segment_enters_any({10, 0}, {0, 10}) == false);  // a diagonal enters
  EXPECT_TRUE(s.segment_enters_any({-5, 5}, {15, 5}));
  EXPECT_TRUE(s.segment_enters_any({5, 5}, {5, 5}));  // a point inside
  EXPECT_FALSE(s.point_inside_any({10, 5}));
  EXPECT_TRUE(s.point_inside_any({9.999, 5}));
}

// The acceptance property: on seeded random tables the tangent-graph path is as short as the
// brute-force visibility-graph path (1e-6 relative) and enters no polygon.
TEST(TangentGraph, ShortestPathsEqualTheVisibilityGraph) {
  std::mt19937_64 rng(20130601);
  const int maps = test::scaled(100);
  int compared = 0, unreachable = 0;
  for (int m = 0; m < maps; ++m) {
    const auto table = test::random_table(rng, 2 + m % 7, 3.0);
    const auto graph = planning::build_tangent_graph(table.circumscribed);
    PathPlanner planner(graph, table.radius_mm);
    test::VisibilityGraph vg(graph.polygons);
    for (int q = 0; q < 6; ++q) {
      const Vec2 s = random_point(rng, table.width_mm, table.height_mm);
      const Vec2 g = random_point(rng, table.width_mm, table.height_mm);
      if (graph.polygons.point_inside_any(s) || graph.polygons.point_inside_any(g)) continue;
      const int is = vg.add_point(graph.polygons, s);
      const int ig = vg.add_point(graph.polygons, g);
      const double expected = vg.dijkstra(is)[static_cast<std::size_t>(ig)];
      vg.remove_last_point();
      vg.remove_last_point();
      const auto r = planner.plan(s, g);
      ++compared;
      if (!std::isfinite(expected)) {
        ++unreachable;
        EXPECT_EQ(r.status, PathStatus::no_path) << "map " << m;
        continue;
      }
      ASSERT_EQ(r.status, PathStatus::found) << "map " << m << " query " << q;
      EXPECT_NEAR(r.length_mm, expected, 1e-6 * expected) << "map " << m << " query " << q;
      EXPECT_NEAR(path_length(r.waypoints), r.length_mm, 1e-9 * r.length_mm);
      EXPECT_EQ(r.waypoints.front(), s);
      EXPECT_EQ(r.waypoints.back(), g);
      expect_path_clear(graph.polygons, r);
    }
  }
  EXPECT_GT(compared, maps);
  RecordProperty("queries", compared);
  RecordProperty("unreachable", unreachable);
}

TEST(PathPlanner, QueriesAndOpponentInsertionDoNotAllocate) {
  std::mt19937_64 rng(3);
  const auto table = test::random_table(rng, 8);
  const auto graph = planning::build_tangent_graph(table.circumscribed);
  PathPlanner planner(graph, table.radius_mm);
  const Polygon box = {{800, 400}, {900, 400}, {900, 500}, {800, 500}};
  const std::array<planning::MovingObstacle, 2> opponents = {
      planning::MovingObstacle{{700, 600}, 120.0, {}}, planning::MovingObstacle{{}, 0.0, box}};
  map::NavGrid grid;
  grid.width = grid.height = 10;
  grid.values.assign(100, 1.0f);
  planner.plan({100, 100}, {1400, 900});  // warm-up: the heap reaches its working size
  g_allocations = 0;
  g_counting = true;
  double sum = 0;
  for (int k = 0; k < 50; ++k) {
    planner.set_moving_obstacles(opponents);
    const auto r = planner.plan(random_point(rng, 1500, 1000), random_point(rng, 1500, 1000));
    sum += r ? r.length_mm : 0.0;
    sum += planning::nav_value(grid, {12.5, 37.5});
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_GT(sum, 0.0);
}

TEST(TangentGraph, RoundTripThroughBundleData) {
  std::mt19937_64 rng(7);
  const auto table = test::random_table(rng, 6);
  const auto graph = planning::build_tangent_graph(table.circumscribed);
  const auto again = planning::from_data(table.circumscribed, planning::to_data(graph, "default"));
  EXPECT_EQ(again.edges, graph.edges);
  ASSERT_EQ(again.nodes.size(), graph.nodes.size());
  map::GraphData bad = planning::to_data(graph, "default");
  bad.edges.push_back({0, static_cast<int>(graph.nodes.size())});
  EXPECT_THROW(planning::from_data(table.circumscribed, bad), Error);
}

// Opponents inserted for one query give the same lengths as a visibility graph that has their
// expanded polygons among the static ones.
TEST(PathPlanner, MovingObstaclesMatchTheVisibilityGraph) {
  std::mt19937_64 rng(42);
  const int maps = test::scaled(40);
  for (int m = 0; m < maps; ++m) {
    const auto table = test::random_table(rng, 2 + m % 5, 3.0);
    const auto graph = planning::build_tangent_graph(table.circumscribed);
    PathPlanner planner(graph, table.radius_mm);
    const Polygon square = {{0, 0}, {120, 0}, {120, 120}, {0, 120}};
    Polygon moved;
    const Vec2 at = random_point(rng, table.width_mm, table.height_mm);
    for (Vec2 v : square) moved.push_back(v + at);
    std::vector<planning::MovingObstacle> opponents = {
        {random_point(rng, table.width_mm, table.height_mm), 100.0, {}}};
    if (m % 2 == 1) opponents.push_back({{}, 0.0, moved});
    ASSERT_TRUE(planner.set_moving_obstacles(opponents));
    std::vector<Polygon> all = table.circumscribed;
    for (int i = 0; i < planner.moving_polygon_count(); ++i) {
      const auto p = planner.moving_polygon(i);
      all.emplace_back(p.begin(), p.end());
      EXPECT_TRUE(geometry::is_convex(all.back()));
    }
    const planning::ConvexSet everything(all);
    test::VisibilityGraph vg(everything);
    for (int q = 0; q < 4; ++q) {
      const Vec2 s = random_point(rng, table.width_mm, table.height_mm);
      const Vec2 g = random_point(rng, table.width_mm, table.height_mm);
      if (everything.point_inside_any(s) || everything.point_inside_any(g)) continue;
      const int is = vg.add_point(everything, s);
      const int ig = vg.add_point(everything, g);
      const double expected = vg.dijkstra(is)[static_cast<std::size_t>(ig)];
      vg.remove_last_point();
      vg.remove_last_point();
      const auto r = planner.plan(s, g);
      if (!std::isfinite(expected)) {
        EXPECT_EQ(r.status, PathStatus::no_path);
        continue;
      }
      ASSERT_EQ(r.status, PathStatus::found) << "map " << m;
      EXPECT_NEAR(r.length_mm, expected, 1e-6 * expected) << "map " << m << " query " << q;
      expect_path_clear(everything, r);
    }
    planner.clear_moving_obstacles();
    EXPECT_EQ(planner.moving_polygon_count(), 0);
  }
}

TEST(PathPlanner, StartInsideLeavesByTheNearestBoundaryPoint) {
  std::mt19937_64 rng(99);
  int checked = 0;
  for (int m = 0; m < test::scaled(30); ++m) {
    const auto table = test::random_table(rng, 4 + m % 4);
    const auto graph = planning::build_tangent_graph(table.circumscribed);
    PathPlanner planner(graph, table.radius_mm);
    Vec2 s = random_point(rng, table.width_mm, table.height_mm);
    if (!graph.polygons.point_inside_any(s)) continue;
    Vec2 exit;
    ASSERT_TRUE(planner.nearest_free_point(s, exit));
    EXPECT_FALSE(graph.polygons.point_inside_any(exit));
    // No free point on any side is nearer (dense sampling).
    for (int p = 0; p < graph.polygons.size(); ++p) {
      const auto v = graph.polygons.vertices(p);
      for (std::size_t i = 0; i < v.size(); ++i) {
        for (int k = 0; k <= 200; ++k) {
          const Vec2 c = v[i] + (v[(i + 1) % v.size()] - v[i]) * (k / 200.0);
          if (!graph.polygons.point_inside_any(c)) {
            EXPECT_GE(distance(c, s), distance(exit, s) - 1e-6);
          }
        }
      }
    }
    const Vec2 g = random_point(rng, table.width_mm, table.height_mm);
    if (graph.polygons.point_inside_any(g)) continue;
    const auto r = planner.plan(s, g);
    if (r.status != PathStatus::found) continue;
    ++checked;
    EXPECT_TRUE(r.start_moved);
    EXPECT_EQ(r.waypoints[0], s);
    EXPECT_EQ(r.waypoints[1], exit);
    expect_path_clear(graph.polygons, r);
  }
  EXPECT_GT(checked, 0);
}

TEST(PathPlanner, EnclosedGoalIsNoPathNotAnError) {
  // A ring of overlapping squares round the goal.
  std::vector<Polygon> ring;
  for (int k = 0; k < 12; ++k) {
    const double a = k * std::numbers::pi / 6;
    const Vec2 c{1000 + 300 * std::cos(a), 1000 + 300 * std::sin(a)};
    ring.push_back(
        {c + Vec2{-120, -120}, c + Vec2{120, -120}, c + Vec2{120, 120}, c + Vec2{-120, 120}});
  }
  const auto graph = planning::build_tangent_graph(ring);
  PathPlanner planner(graph, 100);
  const auto r = planner.plan({100, 100}, {1000, 1000});
  EXPECT_EQ(r.status, PathStatus::no_path);
  EXPECT_FALSE(r);
  EXPECT_STREQ(planning::to_string(r.status), "no_path");
  EXPECT_EQ(planner.plan({kInf, 0}, {1, 1}).status, PathStatus::invalid_point);
  // An opponent that closes a gap: found without it, no path with it.
  // Two walls with a 200 mm gap, expanded by 50 mm like a bundle's pieces (expanded polygons of
  // touching obstacles overlap; polygons that only touched would leave a zero-width gap, which
  // counts as passable since touching is not entering).
  const std::vector<Polygon> pieces = {{{500, 0}, {600, 0}, {600, 900}, {500, 900}},
                                       {{500, 1100}, {600, 1100}, {600, 2000}, {500, 2000}}};
  std::vector<Polygon> walls;
  for (const auto& e : geometry::expand_obstacles(pieces, 2000, 2000, 50.0)) {
    walls.push_back(e.circumscribed);
  }
  const auto g2 = planning::build_tangent_graph(walls);
  PathPlanner p2(g2, 50);
  EXPECT_EQ(p2.plan({100, 1000}, {1000, 1000}).status, PathStatus::found);
  const planning::MovingObstacle opponent{{550, 1000}, 60, {}};
  ASSERT_TRUE(p2.set_moving_obstacles({&opponent, 1}));
  const auto blocked = p2.plan({100, 1000}, {1000, 1000});
  EXPECT_EQ(blocked.status, PathStatus::no_path);
}

// Exact geodesic distance from p to the goal: straight when visible, else through the
// visibility graph's nodes (goal_distance from a Dijkstra at the goal).
double geodesic(const planning::ConvexSet& polygons, const test::VisibilityGraph& vg,
                const std::vector<double>& goal_distance, Vec2 p) {
  double best = kInf;
  for (std::size_t i = 0; i < vg.points.size(); ++i) {
    if (!std::isfinite(goal_distance[i])) continue;
    const double d = distance(p, vg.points[i]) + goal_distance[i];
    if (d >= best) continue;
    if (!polygons.segment_enters_any(p, vg.points[i])) best = d;
  }
  return best;
}

TEST(NavFunction, EmptyTableIsEuclideanWithinTwoPercent) {
  const std::vector<Polygon> none;
  const auto mask = planning::make_free_mask(2000, 1500, none, 0.0, 5.0);
  const Vec2 goal{612.3, 701.7};
  const auto grid = planning::compute_nav_function(mask, goal);
  double worst = 0;
  for (int iy = 0; iy < grid.height; iy += 7) {
    for (int ix = 0; ix < grid.width; ix += 7) {
      const double exact = distance(mask.center(ix, iy), goal);
      const double v = grid.at(ix, iy);
      EXPECT_GE(v, exact - grid.resolution_mm);
      if (exact > 0) worst = std::max(worst, std::abs(v - exact) / exact);
    }
  }
  EXPECT_LT(worst, 0.02);
  RecordProperty("worst_relative_error", std::to_string(worst));
}

TEST(NavFunction, MatchesExactGeodesicsOnRandomTables) {
  std::mt19937_64 rng(5);
  const int maps = test::scaled(20);
  double worst = 0;
  int samples = 0, unreachable = 0;
  for (int m = 0; m < maps; ++m) {
    // Tight circumscribed polygons, so the polygonal geodesic is the exact-shape one.
    const auto table = test::random_table(rng, 3 + m % 6, 0.05);
    const planning::ConvexSet polygons(table.circumscribed);
    const double h = 5.0;
    const auto mask =
        planning::make_free_mask(table.width_mm, table.height_mm, table.pieces, table.radius_mm, h);
    Vec2 goal = random_point(rng, table.width_mm, table.height_mm);
    while (polygons.point_inside_any(goal))
      goal = random_point(rng, table.width_mm, table.height_mm);
    const auto graph = planning::build_tangent_graph(table.circumscribed);
    const std::vector<planning::KnownDistance> known = planning::graph_seeds(graph, goal);
    planning::NavFunctionOptions options;
    options.known = known;
    const auto grid = planning::compute_nav_function(mask, goal, options);
    test::VisibilityGraph vg(polygons);
    const int ig = vg.add_point(polygons, goal);
    const auto dist = vg.dijkstra(ig);
    std::uniform_int_distribution<int> ux(0, grid.width - 1), uy(0, grid.height - 1);
    for (int k = 0; k < 40; ++k) {
      const int ix = ux(rng), iy = uy(rng);
      const Vec2 c = mask.center(ix, iy);
      if (!mask.free[static_cast<std::size_t>(iy * mask.width + ix)] ||
          polygons.point_inside_any(c))
        continue;
      const double exact = geodesic(polygons, vg, dist, c);
      const double v = grid.at(ix, iy);
      ++samples;
      if (!std::isfinite(exact)) {
        ++unreachable;
        EXPECT_FALSE(std::isfinite(v)) << "map " << m << " cell " << ix << "," << iy;
        continue;
      }
      ASSERT_TRUE(std::isfinite(v))
          << "map " << m << " cell " << ix << "," << iy << " exact " << exact;
      EXPECT_GE(v, exact - h) << "map " << m;
      if (exact > 2 * h) {
        EXPECT_LE(std::abs(v - exact), 0.02 * exact) << "map " << m << " exact " << exact;
        worst = std::max(worst, std::abs(v - exact) / exact);
      }
    }
  }
  EXPECT_GT(samples, maps * 10);
  RecordProperty("worst_relative_error", std::to_string(worst));
  RecordProperty("unreachable_samples", unreachable);
}

TEST(NavFunction, CorridorLimitsTheComputedCells) {
  const std::vector<Polygon> none;
  const auto mask = planning::make_free_mask(1000, 1000, none, 0.0, 10.0);
  const std::vector<std::vector<Vec2>> paths = {{{100, 500}, {900, 500}}};
  planning::NavFunctionOptions o;
  o.corridor_mm = 200;
  o.corridor_paths = paths;
  const auto grid = planning::compute_nav_function(mask, {900, 500}, o);
  EXPECT_TRUE(std::isfinite(grid.at(10, 50)));
  EXPECT_FALSE(std::isfinite(grid.at(10, 80)));
  EXPECT_NEAR(grid.at(10, 49), distance(mask.center(10, 49), {900, 500}), 2.0);
  // A diagonal corridor: exactly the cells whose centre is within half the width of the path.
  const std::vector<std::vector<Vec2>> diagonal = {{{100, 150}, {640, 870}, {910, 300}}};
  o.corridor_paths = diagonal;
  o.corridor_mm = 130;
  const auto g2 = planning::compute_nav_function(mask, {910, 300}, o);
  for (int iy = 0; iy < g2.height; ++iy) {
    for (int ix = 0; ix < g2.width; ++ix) {
      const Vec2 c = mask.center(ix, iy);
      const double d = std::min(geometry::distance_to_segment(c, {100, 150}, {640, 870}),
                                geometry::distance_to_segment(c, {640, 870}, {910, 300}));
      if (std::abs(d - 65) < 1e-6) continue;
      EXPECT_EQ(std::isfinite(g2.at(ix, iy)), d < 65) << ix << ", " << iy;
    }
  }
}

TEST(NavFunction, BilinearReadingAndNpyRoundTrip) {
  map::NavGrid g;
  g.width = 4;
  g.height = 3;
  g.resolution_mm = 10;
  g.origin_mm = {100, 200};
  for (int iy = 0; iy < 3; ++iy) {
    for (int ix = 0; ix < 4; ++ix) g.values.push_back(static_cast<float>(2 * ix + 3 * iy));
  }
  // Linear field: bilinear reading is exact between centres.
  EXPECT_NEAR(planning::nav_value(g, {100 + 15 + 2.5, 200 + 5 + 10}), 2 * 1.25 + 3 * 1.0, 1e-9);
  g.values[5] = std::numeric_limits<float>::infinity();
  EXPECT_TRUE(std::isfinite(planning::nav_value(g, {117, 213})));
  EXPECT_FALSE(std::isfinite(planning::nav_value(g, {0, 0})));
  const std::string bytes = map::encode_npy(g);
  EXPECT_EQ(bytes.substr(1, 5), "NUMPY");
  EXPECT_EQ((bytes.find('\n') + 1) % 64, 0u);
  map::NavGrid back;
  back.width = 4;
  back.height = 3;
  EXPECT_EQ(map::decode_npy(bytes, back), "");
  EXPECT_EQ(std::memcmp(back.values.data(), g.values.data(), 12 * sizeof(float)), 0);
  back.width = 5;
  EXPECT_NE(map::decode_npy(bytes, back), "");
  back.width = 4;
  EXPECT_NE(map::decode_npy(bytes.substr(0, bytes.size() - 4), back), "");
}

}  // namespace
