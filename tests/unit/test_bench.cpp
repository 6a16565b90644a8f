// nav::bench: percentiles, the measurement loop, the 8-connected Dijkstra NF reference against
// straight-line distances on an empty table, and the seeded fixtures.

#include <cairo.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <random>
#include <sstream>

#include "nav/bench/fixtures.hpp"
#include "nav/bench/measure.hpp"
#include "nav/bench/nf_reference.hpp"
#include "nav/bench/plot.hpp"
#include "nav/collision/free_distance.hpp"
#include "nav/core/error.hpp"
#include "nav/geometry/expansion.hpp"

namespace {

using nav::bench::Summary;

TEST(Summarize, NearestRankPercentilesOfAShuffledSequence) {
  std::vector<double> ns(200);
  std::iota(ns.begin(), ns.end(), 1.0);  // 1 ... 200
  std::shuffle(ns.begin(), ns.end(), std::mt19937_64(3));
  const Summary s = nav::bench::summarize("x", ns, 4);
  EXPECT_EQ(s.median_ns, 100);
  EXPECT_EQ(s.p90_ns, 180);
  EXPECT_EQ(s.p99_ns, 198);
  EXPECT_EQ(s.max_ns, 200);
  EXPECT_EQ(s.iterations, 200);
  EXPECT_EQ(s.batch, 4);
}

TEST(Summarize, SingleSampleIsEveryPercentile) {
  std::vector<double> ns{7.0};
  const Summary s = nav::bench::summarize("x", ns, 1);
  EXPECT_EQ(s.median_ns, 7);
  EXPECT_EQ(s.p99_ns, 7);
  EXPECT_EQ(s.max_ns, 7);
}

TEST(Measure, CallsWarmupPlusIterationsTimesBatchAndHonoursExactIterations) {
  nav::bench::MeasureOptions o;
  o.warmup = 3;
  o.iterations = 5;
  o.min_iterations = 5;
  o.batch = 7;
  std::int64_t calls = 0, last = -1;
  const Summary s = nav::bench::measure("count", o, [&](std::int64_t k) {
    ++calls;
    last = k;
  });
  EXPECT_EQ(calls, (3 + 5) * 7);
  EXPECT_EQ(last, calls - 1);  // k counts every call, warm-up included
  EXPECT_EQ(s.iterations, 5);
  EXPECT_LE(s.median_ns, s.p90_ns);
  EXPECT_LE(s.p90_ns, s.p99_ns);
  EXPECT_LE(s.p99_ns, s.max_ns);
}

TEST(Measure, TimeCapLowersIterationsButKeepsTheMinimum) {
  nav::bench::MeasureOptions o;
  o.warmup = 2;
  o.iterations = 1000000;
  o.min_iterations = 4;
  o.max_seconds = 1e-6;  // far less than one call: the minimum wins
  std::int64_t calls = 0;
  const auto spin = [&](std::int64_t) {
    volatile double x = 0;
    for (int i = 0; i < 20000; ++i) x = x + 1.0;
    ++calls;
  };
  EXPECT_EQ(nav::bench::measure("capped", o, spin).iterations, 4);
  EXPECT_EQ(calls, 6);
}

nav::planning::FreeMask empty_mask(int w, int h, double res) {
  nav::planning::FreeMask m;
  m.width = w;
  m.height = h;
  m.resolution_mm = res;
  m.free.assign(static_cast<std::size_t>(w * h), 1);
  return m;
}

TEST(Dijkstra8, ExactAlongAxesAndDiagonalsAtMostEightPointThreePercentLongElsewhere) {
  const auto mask = empty_mask(81, 61, 10.0);
  const nav::geometry::Vec2 goal = mask.center(40, 30);
  const std::vector<float> d = nav::bench::dijkstra8_nav_function(mask, goal);
  double worst = 0;
  for (int iy = 0; iy < mask.height; ++iy) {
    for (int ix = 0; ix < mask.width; ++ix) {
      const double exact = distance(mask.center(ix, iy), goal);
      const double got = d[static_cast<std::size_t>(iy * mask.width + ix)];
      ASSERT_GE(got, exact - 1e-3) << ix << "," << iy;  // never shorter than straight
      const int dx = std::abs(ix - 40), dy = std::abs(iy - 30);
      if (dx == 0 || dy == 0 || dx == dy) {
        EXPECT_NEAR(got, exact, 1e-2) << ix << "," << iy;
      }
      if (exact > 0) worst = std::max(worst, (got - exact) / exact);
    }
  }
  // The 8-connected metric's largest excess is 1/cos(22.5°)-ish: sqrt(4 - 2 sqrt 2) - 1 = 8.24 %.
  EXPECT_GT(worst, 0.07);
  EXPECT_LT(worst, 0.0825);
}

TEST(Dijkstra8, BlockedCellsAreInfiniteAndForceADetour) {
  auto mask = empty_mask(21, 21, 10.0);
  for (int iy = 0; iy < 20; ++iy) mask.free[static_cast<std::size_t>(iy * 21 + 10)] = 0;  // wall
  const auto d = nav::bench::dijkstra8_nav_function(mask, mask.center(5, 5));
  EXPECT_TRUE(std::isinf(d[static_cast<std::size_t>(5 * 21 + 10)]));
  // Straight across is 100 mm; round the wall's free top end it is much longer.
  EXPECT_GT(d[static_cast<std::size_t>(5 * 21 + 15)], 250.0);
}

nav::map::Robot eurobot_robot() {
  nav::map::Robot r;
  r.wheel_base_mm = 260;
  r.max_wheel_speed_mm_s = 800;
  r.max_wheel_accel_mm_s2 = 1500;
  r.cycle_s = 0.02;
  r.shapes = {{"default", nav::bench::regular_robot(4, 180)}};
  return r;
}

TEST(Fixtures, RandomTablesAreSeededAndInside) {
  const auto a = nav::bench::random_table({3000, 2000}, eurobot_robot(), 50, 9);
  const auto b = nav::bench::random_table({3000, 2000}, eurobot_robot(), 50, 9);
  ASSERT_EQ(a.obstacles.size(), 50u);
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    EXPECT_EQ(a.obstacles[i].polygon, b.obstacles[i].polygon);
    EXPECT_GT(nav::geometry::area(a.obstacles[i].polygon), 0.0);  // counter-clockwise
    for (auto v : a.obstacles[i].polygon) {
      EXPECT_TRUE(v.x > 0 && v.x < 3000 && v.y > 0 && v.y < 2000);
    }
  }
}

TEST(Fixtures, CollisionQueriesStartFreeAndCycleInputsOutsideExpandedPieces) {
  const auto m = nav::bench::random_table({3000, 2000}, eurobot_robot(), 30, 4);
  const auto bundle = nav::bench::build_bundle_of(m, m.name);
  const auto world = nav::collision::make_collision_world(bundle, "default");
  const auto queries = nav::bench::random_collision_queries(world, m, 200, 5);
  ASSERT_EQ(queries.size(), 200u);
  for (const auto& q : queries) {
    EXPECT_FALSE(nav::collision::footprint_touches(world, q.motion.start));
    EXPECT_GT(q.max_progress, 0.0);
  }
  const auto inputs = nav::bench::random_cycle_inputs(bundle, "default", 100, 5);
  ASSERT_EQ(inputs.size(), 100u);
  for (const auto& in : inputs) {
    for (const auto& e : bundle.shapes.front().pieces) {
      EXPECT_FALSE(nav::geometry::inside_expanded(e.expanded, in.pose.position()));
    }
  }
}

TEST(Fixtures, RegularRobotHasItsCircumradius) {
  const auto p = nav::bench::regular_robot(7, 150);
  ASSERT_EQ(p.size(), 7u);
  for (auto v : p) EXPECT_NEAR(std::hypot(v.x, v.y), 150, 1e-9);
  EXPECT_GT(nav::geometry::area(p), 0.0);
}

TEST(ProgressBar, DrawsPercentOnceEachAndClearsItsLine) {
  std::ostringstream out;
  {
    nav::bench::ProgressBar bar(&out, "grid", true);
    bar.update(0.5);
    bar.update(0.501);  // same percent: nothing new
    bar.update(1.0);
  }
  const std::string s = out.str();
  EXPECT_NE(s.find("\r  grid [###############...............] 50%"), std::string::npos) << s;
  EXPECT_NE(s.find("] 100%"), std::string::npos);
  EXPECT_EQ(s.find("50%"), s.rfind("50%"));
  EXPECT_EQ(s.back(), '\r');  // cleared, the cursor back at the start of the line
  std::ostringstream quiet;
  nav::bench::ProgressBar off(&quiet, "grid", false);
  off.update(0.5);
  off.finish();
  EXPECT_TRUE(quiet.str().empty());
}

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("nav-test-bench-" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(Plot, WritesAPngOfTheStatedSizeAndNoTemporaryFile) {
  const auto dir = scratch("plot");
  nav::bench::Plot plot{
      "t", "size (count)", "time", true, {{"a", {1, 10, 100}, {50, 500, 5e6}}}, {{"20 ms", 2e7}}};
  const std::string path = (dir / "p.png").string();
  nav::bench::write_plot_png(plot, path);
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  ASSERT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(s), 900);
  EXPECT_EQ(cairo_image_surface_get_height(s), 600);
  cairo_surface_destroy(s);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1);
  std::filesystem::remove_all(dir);
}

TEST(Plot, NoPlottablePointIsAnError) {
  nav::bench::Plot plot{"t", "x", "y", false, {{"a", {0, -1}, {1, 2}}}, {}};
  EXPECT_THROW(nav::bench::write_plot_png(plot, "/nonexistent/never.png"), nav::Error);
}

}  // namespace
