// Feasibility up front (nav/run/feasibility.hpp, issue #17): the poses of maps/eurobot.yaml the
// issue names, the mission check's messages and chosen headings, and the geometry against an
// independent reference (exact polygon intersection with the map's own polygons, headings
// sampled densely) on seeded random tables.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <random>
#include <set>

#include "nav/collision/free_distance.hpp"
#include "nav/collision/world.hpp"
#include "nav/core/error.hpp"
#include "nav/geometry/kinematics.hpp"
#include "nav/map/build.hpp"
#include "nav/map/load.hpp"
#include "nav/run/feasibility.hpp"

#include "random_polygons.hpp"
#include "true_contact.hpp"

namespace {

using namespace nav;
using geometry::Pose;
using geometry::Vec2;

constexpr double kDeg = std::numbers::pi / 180.0;

const map::Bundle& eurobot() {
  static const map::Bundle b = [] {
    const std::string path = std::string(NAV_SOURCE_DIR) + "/maps/eurobot.yaml";
    return map::build_bundle(map::load_map_file(path), path, "");
  }();
  return b;
}

const collision::CollisionWorld& eurobot_grown() {
  static const collision::CollisionWorld w =
      collision::make_collision_world(eurobot(), "default", collision::kDefaultSafetyMargin_mm);
  return w;
}

run::Mission one_goal(const std::string& text) {
  run::Mission m;
  m.legs.push_back(run::parse_goal_argument(text, eurobot().map));
  return m;
}

// The message check_mission_feasibility throws ("" when it accepts); true_start as with
// --bus sim.
std::string refusal(run::Mission& mission, const Pose& start,
                    std::optional<Pose> true_start = std::nullopt) {
  try {
    run::check_mission_feasibility(eurobot(), mission, start, run::RunParams{}, true_start);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

const Pose kStart{400, 500, 0};

TEST(Feasibility, TheTotemsCentreAndJustAboveItFitAtNoHeading) {
  run::Mission centre = one_goal("1500,900");
  EXPECT_EQ(refusal(centre, kStart),
            "goal 1 (1500, 900): the outline of shape 'default', grown by the 10 mm safety "
            "margin, overlaps obstacle 'totem' at every heading, anywhere within the 20 mm goal "
            "tolerance");
  // 15 mm above the totem's edge: the fulcrum is 100 mm from the outline's nearest side.
  run::Mission above = one_goal("1500,1040");
  EXPECT_EQ(refusal(above, kStart),
            "goal 1 (1500, 1040): the outline of shape 'default', grown by the 10 mm safety "
            "margin, overlaps obstacle 'totem' at every heading, anywhere within the 20 mm goal "
            "tolerance");
  // With a heading, at that heading only.
  run::Mission heading = one_goal("1500,1040,90");
  EXPECT_EQ(refusal(heading, kStart),
            "goal 1 (1500, 1040, 90 deg): the outline of shape 'default', grown by the 10 mm "
            "safety margin, overlaps obstacle 'totem' anywhere within the 20 mm goal tolerance");
}

TEST(Feasibility, AStartInsideAnObstacleIsRefused) {
  run::Mission m = one_goal("target");
  // Told on a real robot: deeper than the safety margin it cannot be there.
  EXPECT_EQ(refusal(m, {1500, 900, 0}),
            "start (1500, 900, 0 deg): the outline of shape 'default', shrunk by the 10 mm "
            "safety margin, overlaps obstacle 'totem'");
  EXPECT_EQ(refusal(m, {750, 120 + 140 - 15, 0}),
            "start (750, 245, 0 deg): the outline of shape 'default', shrunk by the 10 mm safety "
            "margin, overlaps obstacle 'depot_left'");
  // 5 mm inside the depot: a placement error the controller backs out of (scenario
  // start-5mm-inside-obstacle), accepted; touching it too.
  EXPECT_EQ(refusal(m, {750, 120 + 140 - 5, 0}), "");
  EXPECT_EQ(refusal(m, {750, 120 + 140, 0}), "");
  // Simulated, the robot stands where it is told (plus sim.start_error): the exact outline.
  EXPECT_EQ(refusal(m, {1500, 900, 0}, Pose{1500, 900, 0}),
            "start (1500, 900, 0 deg): the outline of shape 'default' overlaps obstacle 'totem'");
  EXPECT_EQ(refusal(m, {750, 255, 0}, Pose{750, 255, 0}),
            "start (750, 255, 0 deg): the outline of shape 'default' overlaps obstacle "
            "'depot_left'");
  EXPECT_EQ(refusal(m, {750, 260, 0}, Pose{750, 260, 0}),
            "start (750, 260, 0 deg): the outline of shape 'default' overlaps obstacle "
            "'depot_left'");  // touching
  EXPECT_EQ(refusal(m, {750, 255, 0}, Pose{750, 265, 0}), "");
  EXPECT_EQ(refusal(m, {750, 300, 0}, Pose{750, 255, 0}),
            "the simulated robot's true start (--start with sim.start_error) (750, 255, 0 deg): "
            "the outline of shape 'default' overlaps obstacle 'depot_left'");
}

TEST(Feasibility, AGoalFitsWhenTheGrownOutlineFitsWithinTheGoalTolerance) {
  // Scenario mission-shape-change: arm_open's arm reaches the stage (y >= 1550) exactly at
  // (1500, 1300, 90), 10 mm into it grown; the robot stops within 20 mm, so it is reachable.
  run::Mission m;
  run::Leg leg = run::parse_goal_argument("1500,1300,90", eurobot().map);
  leg.shape = "arm_open";
  m.legs.push_back(leg);
  EXPECT_EQ(refusal(m, kStart), "");
  // 20 mm further the grown outline is 30 mm in: no pose within 20 mm fits.
  m.legs[0].goal.y_mm = 1320;
  EXPECT_EQ(refusal(m, kStart),
            "goal 1 (1500, 1320, 90 deg): the outline of shape 'arm_open', grown by the 10 mm "
            "safety margin, overlaps obstacle 'stage' anywhere within the 20 mm goal tolerance");
}

TEST(Feasibility, OutsideTheTableAndAcrossItsEdge) {
  run::Mission outside = one_goal("3100,500");
  EXPECT_EQ(refusal(outside, kStart), "goal 1 (3100, 500): is outside the table (3000 x 2000 mm)");
  run::Mission outside_heading = one_goal("3100,500,0");
  EXPECT_EQ(refusal(outside_heading, kStart),
            "goal 1 (3100, 500, 0 deg): is outside the table (3000 x 2000 mm)");
  run::Mission across = one_goal("2950,500,0");
  EXPECT_EQ(refusal(across, kStart),
            "goal 1 (2950, 500, 0 deg): the outline of shape 'default', grown by the 10 mm "
            "safety margin, overlaps the table's edge anywhere within the 20 mm goal tolerance");
  run::Mission start_ok = one_goal("target");
  EXPECT_EQ(refusal(start_ok, {-20, 500, 0}),
            "start (-20, 500, 0 deg): is outside the table (3000 x 2000 mm)");
  // Two things at once are both named.
  run::Mission corner = one_goal("950,100,0");
  EXPECT_EQ(
      refusal(corner, kStart),
      "goal 1 (950, 100, 0 deg): the outline of shape 'default', grown by the 10 mm "
      "safety margin, overlaps obstacle 'depot_left' and the table's edge anywhere within the "
      "20 mm goal tolerance");
}

TEST(Feasibility, AGoalThatFitsEverywhereIsUnchanged) {
  run::Mission m = one_goal("2600,500");
  const auto chosen = run::check_mission_feasibility(eurobot(), m, kStart, run::RunParams{});
  EXPECT_TRUE(chosen.empty());
  EXPECT_FALSE(m.legs[0].final_heading);
  EXPECT_EQ(m.legs[0].goal.theta_rad, 0.0);
  const run::Feasibility check(eurobot(), eurobot_grown());
  const run::HeadingFit fit = check.any_heading({2600, 500}, 0.0, 3 * kDeg);
  EXPECT_TRUE(fit.fits_somewhere);
  EXPECT_TRUE(fit.fits_everywhere);
  // A named goal keeps its heading.
  run::Mission named = one_goal("target");
  EXPECT_TRUE(run::check_mission_feasibility(eurobot(), named, kStart, {}).empty());
  EXPECT_DOUBLE_EQ(named.legs[0].goal.theta_rad, std::numbers::pi);
}

// Dense reference of the fitting headings at a position: sample i at -pi + i * step.
std::vector<bool> dense_fits(const collision::CollisionWorld& world, Vec2 p, int samples) {
  std::vector<bool> fits(static_cast<std::size_t>(samples));
  for (int i = 0; i < samples; ++i) {
    const Pose pose{p.x, p.y, -std::numbers::pi + 2 * std::numbers::pi * i / samples};
    fits[static_cast<std::size_t>(i)] = !collision::footprint_touches(world, pose);
  }
  return fits;
}

// The sampled heading nearest to `preferred` whose whole +-keep neighbourhood fits (the rule
// any_heading documents), or NaN.
double dense_nearest(const std::vector<bool>& fits, double preferred, double keep) {
  const int n = static_cast<int>(fits.size());
  const double step = 2 * std::numbers::pi / n;
  const int reach = static_cast<int>(std::ceil(keep / step));
  double best = NAN, best_d = INFINITY;
  for (int i = 0; i < n; ++i) {
    bool ok = true;
    for (int k = -reach; k <= reach && ok; ++k)
      ok = fits[static_cast<std::size_t>((i + k + n) % n)];
    if (!ok) continue;
    const double h = -std::numbers::pi + step * i;
    const double d = std::abs(geometry::wrap_angle(h - preferred));
    if (d < best_d) {
      best_d = d;
      best = h;
    }
  }
  return best;
}

TEST(Feasibility, AGoalThatFitsOnlyAtSomeHeadingsGetsTheNearestToItsBearing) {
  // Above the ledge (x 2500..2800, y <= 1080), 300 mm wide like the grown outline: 110 mm behind
  // the fulcrum, 150 mm ahead and to the sides, so at y = 1210 (20 mm off) only the back may face
  // it.
  run::Mission m = one_goal("2650,1210");
  const auto chosen = run::check_mission_feasibility(eurobot(), m, kStart, run::RunParams{});
  ASSERT_EQ(chosen.size(), 1u);
  const run::Leg& leg = m.legs[0];
  EXPECT_TRUE(leg.final_heading);
  const double bearing = std::atan2(1210.0 - 500.0, 2650.0 - 400.0);
  EXPECT_NEAR(chosen[0].bearing_rad, bearing, 1e-12);
  EXPECT_DOUBLE_EQ(chosen[0].heading_rad, leg.goal.theta_rad);
  EXPECT_FALSE(collision::footprint_touches(eurobot_grown(), leg.goal));
  // The turns 3 degrees (the heading tolerance) either way stay free too.
  const run::RunParams params;
  for (double d : {-1.0, 1.0}) {
    Pose p = leg.goal;
    p.theta_rad += d * params.heading_tolerance_rad;
    EXPECT_FALSE(collision::footprint_touches(eurobot_grown(), p)) << d;
  }
  // The dense reference (0.05 degrees) agrees on the heading.
  const std::vector<bool> fits = dense_fits(eurobot_grown(), {2650, 1210}, 7200);
  const double expected = dense_nearest(fits, bearing, params.heading_tolerance_rad);
  ASSERT_FALSE(std::isnan(expected));
  EXPECT_NEAR(geometry::wrap_angle(leg.goal.theta_rad - expected), 0.0, 0.1 * kDeg);
  // Back to the ledge, turned towards the bearing it arrives on (from the south-west).
  EXPECT_GT(leg.goal.theta_rad, bearing);
  EXPECT_LT(leg.goal.theta_rad, 90 * kDeg);
}

TEST(Feasibility, ConcaveObstaclesAreNamedThroughTheirPieces) {
  // The stage is a T decomposed into convex pieces: each names the stage.
  const run::Feasibility check(eurobot(), eurobot_grown());
  for (const Vec2 p : {Vec2{1200, 1900}, Vec2{1500, 1600}, Vec2{1800, 1900}}) {
    const run::PoseFit fit = check.at({p.x, p.y, 0.3});
    ASSERT_EQ(fit.obstacles.size(), 1u);
    EXPECT_EQ(eurobot().obstacles[fit.obstacles[0]].name, "stage");
  }
}

// ---- against the reference on random tables ----

struct RandomField {
  map::Bundle bundle;
  collision::CollisionWorld grown;
};

RandomField random_field(std::uint64_t seed) {
  test::Rng rng(seed);
  map::Map m = eurobot().map;
  m.obstacles.clear();
  m.goals.clear();
  const int count = test::uniform_int(rng, 4, 10);
  for (int i = 0; i < count; ++i) {
    test::StarOptions o;
    o.n = test::uniform_int(rng, 3, 10);
    o.r_min_mm = 30;
    o.r_max_mm = test::uniform(rng, 60, 250);
    geometry::Polygon poly = test::random_star(rng, o);
    const Vec2 c{test::uniform(rng, 300, m.table.width_mm - 300),
                 test::uniform(rng, 300, m.table.height_mm - 300)};
    for (Vec2& v : poly) v = v + c;
    // Not "o" + to_string(i): g++ 12 at -O3 warns of a bogus memcpy bound there
    // (stringop-overflow).
    std::string name = "o";
    name += std::to_string(i);
    m.obstacles.push_back({name, poly, std::nullopt, {}});
  }
  RandomField f;
  f.bundle = map::build_bundle(m, "", "");
  const std::string shape = seed % 2 == 0 ? "default" : "arm_open";
  f.grown = collision::make_collision_world(f.bundle, shape, test::uniform(rng, 0, 20));
  return f;
}

// Reference: the grown outline at the pose against each map polygon, exactly (touching counts).
run::PoseFit reference_at(const RandomField& f, const Pose& pose) {
  run::PoseFit fit;
  const map::Table& t = f.bundle.map.table;
  fit.off_table =
      pose.x_mm < 0 || pose.x_mm > t.width_mm || pose.y_mm < 0 || pose.y_mm > t.height_mm;
  geometry::Polygon outline;
  for (const Vec2 v : f.grown.robot) outline.push_back(geometry::to_world(pose, v));
  for (const Vec2 w : outline) {
    if (!(w.x > 0 && w.x < t.width_mm && w.y > 0 && w.y < t.height_mm)) fit.edge = true;
  }
  for (std::size_t i = 0; i < f.bundle.map.obstacles.size(); ++i) {
    if (test::polygons_meet(outline, f.bundle.map.obstacles[i].polygon)) {
      fit.obstacles.push_back(static_cast<int>(i));
    }
  }
  return fit;
}

Vec2 random_position(test::Rng& rng, const map::Bundle& b) {
  // Half of them near an obstacle's vertex, where the answers are interesting.
  if (test::uniform(rng, 0, 1) < 0.5 && !b.map.obstacles.empty()) {
    const auto& poly = b.map
                           .obstacles[static_cast<std::size_t>(test::uniform_int(
                               rng, 0, static_cast<int>(b.map.obstacles.size()) - 1))]
                           .polygon;
    const Vec2 v = poly[static_cast<std::size_t>(
        test::uniform_int(rng, 0, static_cast<int>(poly.size()) - 1))];
    return v + Vec2{test::uniform(rng, -250, 250), test::uniform(rng, -250, 250)};
  }
  return {test::uniform(rng, -50, b.map.table.width_mm + 50),
          test::uniform(rng, -50, b.map.table.height_mm + 50)};
}

TEST(Feasibility, APoseMatchesTheExactReferenceOnRandomTables) {
  int checked = 0, blocked = 0, named_two = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const RandomField f = random_field(seed);
    const run::Feasibility check(f.bundle, f.grown);
    test::Rng rng(seed * 7919);
    for (int k = 0; k < 40; ++k) {
      const Vec2 p = random_position(rng, f.bundle);
      const Pose pose{p.x, p.y, test::uniform(rng, -std::numbers::pi, std::numbers::pi)};
      const run::PoseFit got = check.at(pose);
      const run::PoseFit want = reference_at(f, pose);
      std::vector<int> a = got.obstacles, b = want.obstacles;
      std::sort(a.begin(), a.end());
      std::sort(b.begin(), b.end());
      ASSERT_EQ(a, b) << "seed " << seed << " pose " << run::describe_pose(pose);
      ASSERT_EQ(got.off_table, want.off_table) << run::describe_pose(pose);
      ASSERT_EQ(got.edge, want.edge) << run::describe_pose(pose);
      ++checked;
      blocked += got.fits() ? 0 : 1;
      named_two += a.size() >= 2 ? 1 : 0;
    }
  }
  EXPECT_EQ(checked, 400);
  // The sample is not trivial: many poses blocked, some by two obstacles at once.
  EXPECT_GT(blocked, 100);
  EXPECT_GT(named_two, 5);
}

TEST(Feasibility, TheHeadingSearchMatchesADenseReferenceOnRandomTables) {
  constexpr int kDense = 1440;  // every 0.25 degrees
  const double keep = 3 * kDeg;
  int none = 0, all = 0, some = 0;
  for (std::uint64_t seed = 11; seed <= 20; ++seed) {
    const RandomField f = random_field(seed);
    const run::Feasibility check(f.bundle, f.grown);
    test::Rng rng(seed * 104729);
    for (int k = 0; k < 25; ++k) {
      const Vec2 p = random_position(rng, f.bundle);
      const double preferred = test::uniform(rng, -std::numbers::pi, std::numbers::pi);
      const run::HeadingFit fit = check.any_heading(p, preferred, keep);
      const std::vector<bool> dense = dense_fits(f.grown, p, kDense);
      const auto fitting = std::count(dense.begin(), dense.end(), true);
      const std::string where = "seed " + std::to_string(seed) + " at " + run::describe_point(p);
      const bool on_table = p.x >= 0 && p.x <= 3000 && p.y >= 0 && p.y <= 2000;
      if (!fit.fits_somewhere) {
        ++none;
        // A window the 1-degree samples miss is narrower than 1 degree (4 dense samples).
        EXPECT_LE(fitting, on_table ? 4 : kDense) << where;
        if (on_table) {
          // Each heading's obstacles are in the union it names.
          for (int i = 0; i < kDense; i += 37) {
            const run::PoseFit at =
                check.at({p.x, p.y, -std::numbers::pi + 2 * std::numbers::pi * i / kDense});
            for (int o : at.obstacles) {
              EXPECT_NE(std::find(fit.blocked.obstacles.begin(), fit.blocked.obstacles.end(), o),
                        fit.blocked.obstacles.end())
                  << where;
            }
          }
        } else {
          EXPECT_TRUE(fit.blocked.off_table) << where;
        }
        continue;
      }
      if (fit.fits_everywhere) {
        ++all;
        EXPECT_EQ(fitting, kDense) << where;
        continue;
      }
      ++some;
      EXPECT_LT(fitting, kDense) << where;
      const Pose chosen{p.x, p.y, fit.heading_rad};
      EXPECT_TRUE(reference_at(f, chosen).fits()) << where;
      // The intervals' ends are exact: just inside fits, the dense samples outside all do not.
      for (const auto& [from, to] : fit.intervals) {
        EXPECT_FALSE(collision::footprint_touches(f.grown, {p.x, p.y, from + 1e-6})) << where;
        EXPECT_FALSE(collision::footprint_touches(f.grown, {p.x, p.y, to - 1e-6})) << where;
        EXPECT_TRUE(collision::footprint_touches(f.grown, {p.x, p.y, from - 0.01 * kDeg})) << where;
        EXPECT_TRUE(collision::footprint_touches(f.grown, {p.x, p.y, to + 0.01 * kDeg})) << where;
      }
      // Nearest to the preferred heading, the tolerance inside: as the dense reference finds it
      // (where an interval is wider than twice the tolerance; else it takes the middle).
      // (An interval narrower than twice the tolerance gives its middle: not compared.)
      bool narrow = false;
      for (const auto& [from, to] : fit.intervals)
        narrow = narrow || to - from < 2 * keep + 1 * kDeg;
      const double expected = dense_nearest(dense, preferred, keep);
      if (!std::isnan(expected) && !narrow) {
        const double d_got = std::abs(geometry::wrap_angle(fit.heading_rad - preferred));
        const double d_want = std::abs(geometry::wrap_angle(expected - preferred));
        EXPECT_NEAR(d_got, d_want, 0.5 * kDeg) << where;
      }
    }
  }
  // Every kind of answer occurs.
  EXPECT_GT(none, 10);
  EXPECT_GT(all, 10);
  EXPECT_GT(some, 10);
}

}  // namespace
