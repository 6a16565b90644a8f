// nav::dwa: the window, the samplers (radial against grid on the same rays, stochastic
// reproducibility and coverage), the rankings, and the safety options.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <random>
#include <vector>

#include "nav/collision/free_distance.hpp"
#include "nav/collision/motion.hpp"
#include "nav/dwa/controller.hpp"
#include "nav/dwa/sampler.hpp"
#include "nav/geometry/expansion.hpp"
#include "nav/map/build.hpp"
#include "nav/map/load.hpp"
#include "test_support.hpp"

using namespace nav;
using namespace nav::dwa;
using geometry::Pose;
using geometry::Vec2;

namespace {

const map::Bundle& eurobot() {
  static const map::Bundle b = [] {
    const std::string path = test::source_path("maps/eurobot.yaml");
    return map::build_bundle(map::load_map_file(path), path, "");
  }();
  return b;
}

const collision::CollisionWorld& eurobot_world() {
  static const collision::CollisionWorld w = collision::make_collision_world(eurobot(), "default");
  return w;
}

RobotLimits eurobot_limits() {
  const map::Robot& r = eurobot().map.robot;
  return {r.wheel_base_mm, {r.max_wheel_speed_mm_s, r.max_wheel_accel_mm_s2}, r.cycle_s};
}

// A table with only its borders.
struct EmptyTable {
  map::Bundle bundle;
  collision::CollisionWorld world;
  EmptyTable() {
    map::Map m = eurobot().map;
    m.obstacles.clear();
    m.goals.clear();
    bundle = map::build_bundle(m, "", "");
    world = collision::make_collision_world(bundle, "default");
  }
};
const EmptyTable& empty_table() {
  static const EmptyTable t;
  return t;
}

SamplingContext context_at(const collision::CollisionWorld& world, Pose pose, WheelSpeeds now,
                           bool no_reverse = false) {
  const RobotLimits l = eurobot_limits();
  SamplingContext c;
  c.world = &world;
  c.pose = pose;
  c.window = dynamic_window(now, l.wheels, l.cycle_s, no_reverse);
  c.wheel_base_mm = l.wheel_base_mm;
  c.cycle_s = l.cycle_s;
  c.max_accel_mm_s2 = l.wheels.max_accel_mm_s2;
  return c;
}

// Poses where the default robot is clear of every obstacle (fulcrum outside the expanded shapes
// is sufficient: expansion uses the circumcircle radius).
Pose random_free_pose(std::mt19937_64& rng, const map::Bundle& b) {
  std::uniform_real_distribution<double> x(0, b.map.table.width_mm), y(0, b.map.table.height_mm),
      th(-std::numbers::pi, std::numbers::pi);
  const map::ShapeGeometry& s = *b.find_shape("default");
  for (;;) {
    const Vec2 p{x(rng), y(rng)};
    bool clear = true;
    for (const auto& e : s.pieces) clear = clear && !geometry::inside_expanded(e.expanded, p);
    if (clear) return {p.x, p.y, th(rng)};
  }
}

WheelSpeeds random_speeds(std::mt19937_64& rng, double vmax) {
  std::uniform_real_distribution<double> v(-vmax, vmax);
  return {v(rng), v(rng)};
}

// A synthetic navigation function: Euclidean distance to a goal (no obstacles in the way).
struct DistanceToGoal : NavigationField {
  Vec2 goal;
  explicit DistanceToGoal(Vec2 g) : goal(g) {}
  double value_mm(Vec2 p) const override { return geometry::distance(p, goal); }
  double resolution_mm() const override { return 10.0; }
};

}  // namespace

// ---- window and braking

TEST(Window, ReachableSquareClippedToTheLimits) {
  const WheelLimits l{800, 1500};
  const DynamicWindow w = dynamic_window({0, 790}, l, 0.02);
  EXPECT_DOUBLE_EQ(w.left_min_mm_s, -30);
  EXPECT_DOUBLE_EQ(w.left_max_mm_s, 30);
  EXPECT_DOUBLE_EQ(w.right_min_mm_s, 760);
  EXPECT_DOUBLE_EQ(w.right_max_mm_s, 800);  // clipped
  EXPECT_TRUE(w.contains({0, 800}));
  EXPECT_FALSE(w.contains({0, 801}));
  const DynamicWindow nr = dynamic_window({0, 0}, l, 0.02, true);
  EXPECT_FALSE(nr.contains({-20, 10}));
  EXPECT_TRUE(nr.contains({-10, 20}));
}

TEST(Window, RequiredProgressIsOneCycleThenBrakingOnTheSameArc) {
  // Straight at 600 mm/s, a = 1500 mm/s^2, T = 0.02 s: 12 mm + 600 * 0.4 / 2 = 132 mm.
  const WheelSpeeds v{600, 600};
  EXPECT_DOUBLE_EQ(stop_time_s(v, 1500), 0.4);
  EXPECT_NEAR(required_progress(v, 600, 0.02, 1500), 132.0, 1e-12);
  // Braking keeps the curvature: the faster wheel loses a*T, the other in proportion.
  const WheelSpeeds b = braking_command({300, 600}, 1500, 0.02);
  EXPECT_DOUBLE_EQ(b.right_mm_s, 570);
  EXPECT_DOUBLE_EQ(b.left_mm_s, 285);
  EXPECT_EQ(braking_command({10, -5}, 1500, 0.02), (WheelSpeeds{0, 0}));
}

TEST(Names, RoundTrip) {
  for (auto k : {SamplerKind::grid, SamplerKind::radial, SamplerKind::stochastic_grid,
                 SamplerKind::stochastic_radial}) {
    EXPECT_EQ(parse_sampler_kind(to_string(k)), k);
  }
  EXPECT_EQ(parse_ranking("gdwa-rhc"), Ranking::gdwa_rhc);
  EXPECT_FALSE(parse_sampler_kind("spiral").has_value());
}

// ---- samplers

TEST(Radial, InferredAdmissibilityMatchesAnOwnCheckOnTheSameRay) {
  std::mt19937_64 rng(11);
  const auto& world = eurobot_world();
  SampleSet set(40000);
  SamplerConfig config;
  config.kind = SamplerKind::radial;
  config.resolution = 15;
  long compared = 0, admissible = 0, mismatches = 0;
  for (int round = 0; round < test::scaled(60); ++round) {
    const Pose pose = random_free_pose(rng, eurobot());
    const WheelSpeeds now = random_speeds(rng, 800);
    const SamplingContext c = context_at(world, pose, now);
    sample_window(c, config, {}, set);
    for (const Sample& s : set.samples()) {
      if (s.own_check || s.ray < 0) continue;
      const Sample direct = check_sample(c, s.speeds, config);
      ++compared;
      admissible += direct.admissible;
      // Differences only where the two free progresses straddle the requirement by rounding.
      if (direct.admissible != s.admissible &&
          std::abs(direct.free_progress - s.required_progress) > 1e-6 * (1 + s.required_progress)) {
        ++mismatches;
        ADD_FAILURE() << "speeds " << s.speeds.left_mm_s << "," << s.speeds.right_mm_s
                      << " radial says " << s.admissible << " grid check says "
                      << direct.admissible;
      }
    }
  }
  EXPECT_GT(compared, 1000);
  EXPECT_GT(admissible, compared / 10);
  EXPECT_EQ(mismatches, 0);
}

TEST(Radial, FindsManyMoreAdmissibleSamplesPerCheckThanGrid) {
  std::mt19937_64 rng(5);
  SampleSet set(40000);
  double grid_found = 0, grid_checks = 0, radial_found = 0, radial_checks = 0;
  for (int round = 0; round < test::scaled(40); ++round) {
    const SamplingContext c =
        context_at(eurobot_world(), random_free_pose(rng, eurobot()), random_speeds(rng, 800));
    SamplerConfig g;
    g.kind = SamplerKind::grid;
    auto st = sample_window(c, g, {}, set);
    grid_found += st.admissible;
    grid_checks += st.checks;
    SamplerConfig r;
    r.kind = SamplerKind::radial;
    st = sample_window(c, r, {}, set);
    radial_found += st.admissible;
    radial_checks += st.checks;
  }
  const double ratio = (radial_found / radial_checks) / (grid_found / grid_checks);
  std::printf("admissible per check: grid %.3f, radial %.3f, ratio %.1f\n",
              grid_found / grid_checks, radial_found / radial_checks, ratio);
  EXPECT_GE(ratio, 5.0);
}

TEST(Stochastic, ReproducibleWithASeedAndDifferentWithAnother) {
  const SamplingContext c = context_at(eurobot_world(), {1000, 1000, 0.3}, {200, 250});
  for (SamplerKind k : {SamplerKind::stochastic_grid, SamplerKind::stochastic_radial}) {
    SamplerConfig config;
    config.kind = k;
    config.seed = 42;
    SampleSet a(40000), b(40000), other(40000);
    Budget budget;
    budget.max_checks = 30;
    sample_window(c, config, budget, a);
    sample_window(c, config, budget, b);
    config.seed = 43;
    sample_window(c, config, budget, other);
    ASSERT_EQ(a.size(), b.size());
    bool differs = a.size() != other.size();
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a.samples()[i].speeds, b.samples()[i].speeds);
      EXPECT_EQ(a.samples()[i].admissible, b.samples()[i].admissible);
      if (i < other.size())
        differs = differs || !(a.samples()[i].speeds == other.samples()[i].speeds);
    }
    EXPECT_TRUE(differs) << to_string(k);
  }
}

// Stated bound: cut at 25 % of the budget (N^2 / 4 checks), the stochastic grid puts in each
// cell of a 4 x 4 partition of the window between 0.5 and 1.5 times the expected count, for
// every seed and cycle; a row-major grid cut there leaves 12 of 16 cells empty.
TEST(Stochastic, GridCoverageWhenCutAtAQuarter) {
  const SamplingContext base = context_at(empty_table().world, {1500, 1000, 0}, {100, 100});
  SamplerConfig config;
  config.kind = SamplerKind::stochastic_grid;
  config.resolution = 21;
  SampleSet set(4000);
  Budget budget;
  budget.max_checks = config.resolution * config.resolution / 4;
  double worst_low = 1e9, worst_high = 0;
  for (std::uint64_t seed = 0; seed < static_cast<std::uint64_t>(test::scaled(50)); ++seed) {
    config.seed = seed;
    SamplingContext c = base;
    c.cycle_index = seed * 7;
    sample_window(c, config, budget, set);
    int cells[4][4] = {};
    for (const Sample& s : set.samples()) {
      const int i = std::min(3, static_cast<int>(4 * (s.speeds.left_mm_s - c.window.left_min_mm_s) /
                                                 c.window.left_span_mm_s()));
      const int j =
          std::min(3, static_cast<int>(4 * (s.speeds.right_mm_s - c.window.right_min_mm_s) /
                                       c.window.right_span_mm_s()));
      ++cells[i][j];
    }
    const double expected = static_cast<double>(set.size()) / 16.0;
    for (auto& row : cells) {
      for (int n : row) {
        worst_low = std::min(worst_low, n / expected);
        worst_high = std::max(worst_high, n / expected);
      }
    }
  }
  std::printf("stochastic grid at 25%%: cell counts between %.2f and %.2f of expected\n", worst_low,
              worst_high);
  EXPECT_GE(worst_low, 0.5);
  EXPECT_LE(worst_high, 1.5);
}

// Stated bound: cut at 25 % of its rays, the stochastic radial sampler leaves no gap between
// neighbouring rays' boundary points wider than 3 / (rays examined) of the far boundary (the
// three-gap theorem gives at most about 2.62 / n for the golden-ratio sequence on a circle).
TEST(Stochastic, RadialCoverageWhenCutAtAQuarter) {
  SamplerConfig config;
  config.kind = SamplerKind::stochastic_radial;
  config.resolution = 21;
  SampleSet set(40000);
  double worst = 0;
  for (std::uint64_t seed = 0; seed < static_cast<std::uint64_t>(test::scaled(50)); ++seed) {
    config.seed = seed;
    // Standing still: the origin is inside the window, every side is far.
    SamplingContext c = context_at(empty_table().world, {1500, 1000, 0}, {0, 0});
    c.cycle_index = seed;
    Budget budget;
    budget.max_checks = 4 * (config.resolution - 1) / 4;
    sample_window(c, config, budget, set);
    std::vector<double> angles;
    for (const Sample& s : set.samples()) {
      if (s.own_check) angles.push_back(std::atan2(s.speeds.right_mm_s, s.speeds.left_mm_s));
    }
    ASSERT_EQ(static_cast<int>(angles.size()), budget.max_checks);
    std::sort(angles.begin(), angles.end());
    double gap = angles.front() + 2 * std::numbers::pi - angles.back();
    for (std::size_t i = 1; i < angles.size(); ++i) gap = std::max(gap, angles[i] - angles[i - 1]);
    // Angles of a square's perimeter points are not uniform in angle: compare in boundary
    // fractions through the worst angular stretch of the square (sqrt 2 at the corners).
    worst = std::max(worst, gap / (2 * std::numbers::pi) * static_cast<double>(angles.size()));
  }
  std::printf("stochastic radial at 25%%: widest gap %.2f / n\n", worst);
  EXPECT_LE(worst, 3.0 * std::sqrt(2.0));
}

TEST(Samplers, HonourTheBudget) {
  const SamplingContext c = context_at(eurobot_world(), {1000, 1000, 0}, {300, 300});
  SampleSet set(40000);
  for (SamplerKind k : {SamplerKind::grid, SamplerKind::radial, SamplerKind::stochastic_grid,
                        SamplerKind::stochastic_radial}) {
    SamplerConfig config;
    config.kind = k;
    Budget budget;
    budget.max_checks = 7;
    const SampleStats st = sample_window(c, config, budget, set);
    EXPECT_EQ(st.checks, 7) << to_string(k);
    EXPECT_TRUE(st.cut_by_budget) << to_string(k);
    budget.max_checks = 1 << 30;
    budget.deadline = std::chrono::steady_clock::now();  // already past
    const SampleStats late = sample_window(c, config, budget, set);
    EXPECT_EQ(late.checks, 0) << to_string(k);
  }
}

TEST(Samplers, NoReverseNeverYieldsNegativeSpeed) {
  std::mt19937_64 rng(3);
  SampleSet set(40000);
  for (int round = 0; round < test::scaled(100); ++round) {
    const SamplingContext c = context_at(eurobot_world(), random_free_pose(rng, eurobot()),
                                         random_speeds(rng, 300), true);
    for (SamplerKind k : {SamplerKind::grid, SamplerKind::radial, SamplerKind::stochastic_grid,
                          SamplerKind::stochastic_radial}) {
      SamplerConfig config;
      config.kind = k;
      sample_window(c, config, {}, set);
      for (const Sample& s : set.samples()) {
        EXPECT_GE(s.speeds.left_mm_s + s.speeds.right_mm_s, 0.0) << to_string(k);
      }
    }
  }
}

// ---- the controller

namespace {
// Perfect tracking: the robot does what it is told for one cycle.
Pose advance(const Pose& p, WheelSpeeds v, const RobotLimits& l) {
  const collision::Motion m =
      collision::motion_from_wheel_speeds(p, v.left_mm_s, v.right_mm_s, l.wheel_base_mm);
  return collision::pose_after(
      m, collision::progress_per_s(v.left_mm_s, v.right_mm_s, l.wheel_base_mm) * l.cycle_s);
}
}  // namespace

TEST(Controller, DwaSteersToAGoalInFreeSpace) {
  for (SamplerKind k : {SamplerKind::grid, SamplerKind::radial, SamplerKind::stochastic_grid,
                        SamplerKind::stochastic_radial}) {
    ControllerParams params;
    params.sampler.kind = k;
    const RobotLimits limits = eurobot_limits();
    Controller c(empty_table().world, limits, params);
    Pose pose{600, 600, 0};
    WheelSpeeds v{0, 0};
    const Vec2 goal{2200, 1400};
    double best = 1e9;
    int turning = 0;
    for (int i = 0; i < 400 && best > 15; ++i) {
      CycleInput in;
      in.pose = pose;
      in.measured = v;
      in.target = goal;
      in.stop_at_target = true;
      const CycleResult r = c.cycle(in);
      ASSERT_NE(r.status, CycleStatus::braking_nothing_admissible) << to_string(k);
      turning += r.status == CycleStatus::turning_in_place;
      v = r.command;
      pose = advance(pose, v, limits);
      best = std::min(best, geometry::distance(pose.position(), goal));
    }
    EXPECT_LT(best, 20.0) << to_string(k);
    EXPECT_EQ(turning, 0) << "heading error 0.46 rad is below the turn-first threshold";
  }
}

// The two tests below: a controller with sampler k on the empty floor, and its input at
// (800, 1000) heading for (2500, 1000) at `measured`, with the moving discs' check.
namespace {
Controller disc_controller(SamplerKind k) {
  ControllerParams params;
  params.sampler.kind = k;
  return Controller(empty_table().world, eurobot_limits(), params);
}
CycleInput disc_input(WheelSpeeds measured, const collision::MovingDiscCheck& check) {
  CycleInput in;
  in.pose = {800, 1000, 0};
  in.measured = measured;
  in.target = {2500, 1000};
  in.disc_check = &check;
  return in;
}
}  // namespace

// Tracked robots as moving discs (docs/sensing.md): on an empty floor, a robot coming head-on
// makes driving on into its way inadmissible (it would stand still at first), and standing
// still too when it arrives within the dwell; the same disc moving away leaves both alone.
TEST(Controller, MovingDiscsRefuseMotionsIntoTheirPredictedWay) {
  const collision::MovingDiscCheck check(empty_table().world);
  for (const SamplerKind k : {SamplerKind::grid, SamplerKind::radial}) {
    SCOPED_TRACE(to_string(k));
    Controller c = disc_controller(k);
    CycleInput in = disc_input({400, 400}, check);
    const auto admissible_ahead = [&](Vec2 disc_at, Vec2 velocity) {
      const collision::MovingDisc d{disc_at, 160, velocity};
      in.discs = std::span(&d, 1);
      c.cycle(in);
      int fast_ahead = 0, stop = 0;
      for (const Sample& x : c.samples()) {
        if (!x.admissible) continue;
        fast_ahead += x.speeds.left_mm_s + x.speeds.right_mm_s > 800 ? 1 : 0;
        stop += x.speeds.left_mm_s == 0 && x.speeds.right_mm_s == 0 ? 1 : 0;
      }
      return std::pair{fast_ahead, stop};
    };
    const auto [coming_fast, coming_stop] = admissible_ahead({1700, 1000}, {-500, 0});
    const auto [going_fast, going_stop] = admissible_ahead({1700, 1000}, {500, 0});
    EXPECT_EQ(coming_fast, 0);
    EXPECT_GT(going_fast, 0);
    EXPECT_EQ(coming_stop, 0);
    (void)going_stop;
  }
}

// A standing robot with a tracked robot coming at it: standing still is not admissible, with
// every sampler, whether (0, 0) is a lattice point of the window (grid) or only the stop sample;
// the same disc going away leaves it admissible. (A lattice point at (0, 0) used to skip the
// disc check: the soak's evading robot stood on it while an opponent drove into it.)
TEST(Controller, StandingStillIsCheckedAgainstTheMovingDiscs) {
  const collision::MovingDiscCheck check(empty_table().world);
  // (The stochastic grid draws no sample at exactly (0, 0).)
  for (const SamplerKind k :
       {SamplerKind::grid, SamplerKind::radial, SamplerKind::stochastic_radial}) {
    SCOPED_TRACE(to_string(k));
    Controller c = disc_controller(k);
    CycleInput in = disc_input({0, 0}, check);
    const auto standing = [&](Vec2 velocity) {
      const collision::MovingDisc d{{1400, 1000}, 160, velocity};
      in.discs = std::span(&d, 1);
      c.cycle(in);
      int seen = 0, admissible = 0;
      for (const Sample& x : c.samples()) {
        if (x.speeds.left_mm_s != 0 || x.speeds.right_mm_s != 0) continue;
        ++seen;
        admissible += x.admissible ? 1 : 0;
      }
      return std::pair{seen, admissible};
    };
    const auto [coming_seen, coming_admissible] = standing({-300, 0});
    const auto [going_seen, going_admissible] = standing({300, 0});
    EXPECT_GT(coming_seen, 0);
    EXPECT_EQ(coming_admissible, 0);
    EXPECT_GT(going_admissible, 0);
    (void)going_seen;
  }
}

// The moving discs' circle test, fast (per-sampling constants, what the fulcrum can reach skips
// discs and instants, squared distances) against the plain reference (SamplerConfig::fast_paths
// = false: the test as it was written first) on seeded states with 1-4 discs, half of them
// coming at the robot, every sampler, dwells from 0 to 3 s, now and then an exact-check budget:
// the same samples with the same flags and free progress, and the same answer from check_sample.
TEST(Samplers, MovingDiscCircleTestFastMatchesTheReference) {
  std::mt19937_64 rng(2718);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const RobotLimits limits = eurobot_limits();
  const collision::MovingDiscCheck eurobot_check(eurobot_world());
  const collision::MovingDiscCheck empty_check(empty_table().world);
  SampleSet fast_set(40000), plain_set(40000);
  long compared = 0, blocked = 0, admissible = 0, direct = 0, direct_blocked = 0;
  for (int i = 0; i < test::scaled(3000); ++i) {
    const bool empty = i % 2 == 0;  // the empty floor leaves more samples to the discs
    const collision::CollisionWorld& world = empty ? empty_table().world : eurobot_world();
    const Pose pose = random_free_pose(rng, eurobot());
    SamplingContext c =
        context_at(world, pose, random_speeds(rng, limits.wheels.max_speed_mm_s), i % 7 == 0);
    std::array<collision::MovingDisc, 4> discs{};
    const int n = 1 + i % 4;
    for (int j = 0; j < n; ++j) {
      const double a = 2 * std::numbers::pi * unit(rng), d = 300 + 1000 * unit(rng);
      const Vec2 at = pose.position() + Vec2{std::cos(a), std::sin(a)} * d;
      // Half of them at the robot (give or take 0.3 rad), a few standing still.
      const double h = unit(rng) < 0.5 ? a + std::numbers::pi + 0.6 * (unit(rng) - 0.5)
                                       : 2 * std::numbers::pi * unit(rng);
      const double v = unit(rng) < 0.1 ? 0.0 : 800 * unit(rng);
      discs[static_cast<std::size_t>(j)] = {at, 150 + 50 * unit(rng),
                                            Vec2{std::cos(h), std::sin(h)} * v};
      // A quarter only for a while (nav-run's turned-round discs: 0.5 s).
      if (j % 4 == 1) discs[static_cast<std::size_t>(j)].moving_for_s = unit(rng);
    }
    c.disc_check = empty ? &empty_check : &eurobot_check;
    c.discs = std::span<const collision::MovingDisc>(discs.data(), static_cast<std::size_t>(n));
    constexpr double kDwells[] = {0.0, 0.5, 2.0, 3.0};
    c.disc_dwell_s = kDwells[(i / 4) % 4];
    c.cycle_index = static_cast<std::uint64_t>(i);
    SamplerConfig config;
    config.kind = static_cast<SamplerKind>((i / 3) % 4);
    config.resolution = i % 5 == 0 ? 15 : 21;
    config.seed = static_cast<std::uint64_t>(i);
    SamplerConfig plain = config;
    plain.fast_paths = false;
    int fast_budget = 5, plain_budget = 5;
    const bool exact = i % 3 == 0;
    c.disc_exact_budget = exact ? &fast_budget : nullptr;
    const SampleStats a = sample_window(c, config, {}, fast_set);
    c.disc_exact_budget = exact ? &plain_budget : nullptr;
    const SampleStats b = sample_window(c, plain, {}, plain_set);
    ASSERT_EQ(fast_set.size(), plain_set.size()) << "state " << i;
    ASSERT_EQ(a.admissible, b.admissible) << "state " << i;
    ASSERT_EQ(a.checks, b.checks) << "state " << i;
    ASSERT_EQ(fast_budget, plain_budget) << "state " << i;
    for (std::size_t k = 0; k < fast_set.size(); ++k) {
      const Sample &f = fast_set.samples()[k], &p = plain_set.samples()[k];
      ASSERT_TRUE(f.speeds == p.speeds && f.admissible == p.admissible &&
                  f.disc_blocked == p.disc_blocked && f.free_progress == p.free_progress &&
                  f.required_progress == p.required_progress && f.own_check == p.own_check)
          << "state " << i << " sample " << k << " speeds " << f.speeds.left_mm_s << ","
          << f.speeds.right_mm_s << " admissible " << f.admissible << "/" << p.admissible
          << " disc_blocked " << f.disc_blocked << "/" << p.disc_blocked;
      ++compared;
      blocked += f.disc_blocked;
      admissible += f.admissible;
    }
    // check_sample on its own (its disc constants made per call), turns in place and standing
    // still among them.
    c.disc_exact_budget = nullptr;
    for (int k = 0; k < 8; ++k) {
      WheelSpeeds v = random_speeds(rng, limits.wheels.max_speed_mm_s);
      if (k == 0) v = {0.0, 0.0};
      if (k == 1) v = {-v.right_mm_s, v.right_mm_s};
      if (k == 2) v = {v.right_mm_s, v.right_mm_s};
      const Sample f = check_sample(c, v, config), p = check_sample(c, v, plain);
      ASSERT_TRUE(f.admissible == p.admissible && f.disc_blocked == p.disc_blocked &&
                  f.free_progress == p.free_progress)
          << "state " << i << " speeds " << v.left_mm_s << "," << v.right_mm_s;
      ++direct;
      direct_blocked += f.disc_blocked;
    }
  }
  std::printf(
      "fast vs reference circle test: %ld samples (%ld refused for the discs, %ld "
      "admissible), %ld direct checks (%ld refused for the discs), 0 differences\n",
      compared, blocked, admissible, direct, direct_blocked);
  EXPECT_GT(blocked, compared / 10);
  EXPECT_GT(admissible, compared / 10);
  EXPECT_GT(direct_blocked, direct / 20);
}

// ControllerParams::fast_paths against the plain reference arithmetic on 1,000 seeded cycles of
// the Eurobot table (both rankings, every sampler, up to 2,500 samples, an opponent now and
// then): the same samples with the same collision answers, scores within 1e-9, and a different
// choice only between tied scores.
TEST(Controller, FastPathsRankLikeThePlainArithmetic) {
  std::mt19937_64 rng(4242);
  const RobotLimits limits = eurobot_limits();
  int differing_choices = 0, compared = 0;
  for (int i = 0; i < 1000; ++i) {
    ControllerParams params;
    params.ranking = i % 2 == 0 ? Ranking::dwa : Ranking::gdwa_rhc;
    params.sampler.kind = static_cast<SamplerKind>((i / 2) % 4);
    const bool radial = params.sampler.kind == SamplerKind::radial ||
                        params.sampler.kind == SamplerKind::stochastic_radial;
    params.sampler.resolution = radial && i % 3 == 0 ? 43 : 15;
    params.sampler.seed = static_cast<std::uint64_t>(i);
    params.no_reverse = i % 5 == 0;
    if (i % 10 != 0) params.turn_first_threshold_rad = 1e9;  // mostly the whole window
    CycleInput in;
    in.pose = random_free_pose(rng, eurobot());
    in.measured = random_speeds(rng, limits.wheels.max_speed_mm_s);
    in.target = {in.pose.x_mm + std::uniform_real_distribution<double>(-800, 800)(rng),
                 in.pose.y_mm + std::uniform_real_distribution<double>(-800, 800)(rng)};
    in.stop_at_target = i % 3 == 1;
    const DistanceToGoal field(in.target);
    in.field = &field;
    // An opponent (a square 300 mm across) somewhere near, every fourth cycle.
    const Vec2 o =
        in.pose.position() + Vec2{std::uniform_real_distribution<double>(-600, 600)(rng),
                                  std::uniform_real_distribution<double>(-600, 600)(rng)};
    const std::vector<Vec2> opponent{o + Vec2{-150, -150}, o + Vec2{150, -150}, o + Vec2{150, 150},
                                     o + Vec2{-150, 150}};
    const collision::MovingObstacle moving[] = {{opponent}};
    if (i % 4 == 3) in.moving = moving;
    Controller fast(eurobot_world(), limits, params);
    params.fast_paths = false;
    Controller plain(eurobot_world(), limits, params);
    const CycleResult a = fast.cycle(in), b = plain.cycle(in);
    ASSERT_EQ(fast.samples().size(), plain.samples().size()) << "cycle " << i;
    EXPECT_EQ(a.status, b.status) << "cycle " << i;
    EXPECT_EQ(a.stats.checks, b.stats.checks) << "cycle " << i;
    EXPECT_EQ(a.stats.admissible, b.stats.admissible) << "cycle " << i;
    for (std::size_t k = 0; k < fast.samples().size(); ++k) {
      const Sample &f = fast.samples()[k], &p = plain.samples()[k];
      ASSERT_TRUE(f.speeds == p.speeds && f.admissible == p.admissible &&
                  f.free_progress == p.free_progress)
          << "cycle " << i << " sample " << k;
      if (std::isinf(f.score) || std::isinf(p.score)) {
        ASSERT_EQ(f.score, p.score) << "cycle " << i << " sample " << k;
      } else {
        ASSERT_NEAR(f.score, p.score, 1e-9) << "cycle " << i << " sample " << k;
      }
    }
    compared += !fast.samples().empty();
    if (a.chosen != b.chosen) {
      ++differing_choices;
      ASSERT_TRUE(a.chosen >= 0 && b.chosen >= 0) << "cycle " << i;
      EXPECT_NEAR(fast.samples()[static_cast<std::size_t>(a.chosen)].score,
                  fast.samples()[static_cast<std::size_t>(b.chosen)].score, 1e-9)
          << "cycle " << i;
    }
  }
  EXPECT_GT(compared, 800);
  std::printf("fast vs plain: %d cycles compared, %d choices differ (ties)\n", compared,
              differing_choices);
  EXPECT_LE(differing_choices, 10);  // ties only
}

TEST(Controller, GdwaPicksTheLowestNfOfTheAdmissibleSamples) {
  const DistanceToGoal field({2500, 1500});
  ControllerParams params;
  params.ranking = Ranking::gdwa_rhc;
  const RobotLimits limits = eurobot_limits();
  Controller c(eurobot_world(), limits, params);
  std::mt19937_64 rng(8);
  for (int i = 0; i < test::scaled(50); ++i) {
    CycleInput in;
    in.pose = random_free_pose(rng, eurobot());
    in.pose.theta_rad = std::atan2(1500 - in.pose.y_mm, 2500 - in.pose.x_mm);  // no turn-first
    in.measured = random_speeds(rng, 400);
    in.field = &field;
    const CycleResult r = c.cycle(in);
    if (r.status != CycleStatus::ok) continue;
    double best = 1e18;
    for (const Sample& s : c.samples()) {
      if (!s.admissible) continue;
      const collision::Motion m = collision::motion_from_wheel_speeds(
          in.pose, s.speeds.left_mm_s, s.speeds.right_mm_s, limits.wheel_base_mm);
      const double rate =
          collision::progress_per_s(s.speeds.left_mm_s, s.speeds.right_mm_s, limits.wheel_base_mm);
      best = std::min(best,
                      field.value_mm(collision::pose_after(m, rate * params.horizon_s).position()));
    }
    const Sample& chosen = c.samples()[static_cast<std::size_t>(r.chosen)];
    EXPECT_DOUBLE_EQ(chosen.score, best);
  }
}

TEST(Controller, TurnsInPlaceFirstWhenFacingAway) {
  ControllerParams params;
  const RobotLimits limits = eurobot_limits();
  Controller c(empty_table().world, limits, params);
  CycleInput in;
  in.pose = {1500, 1000, 0};
  in.target = {500, 1100};  // behind, slightly to the left: turn counter-clockwise
  const CycleResult r = c.cycle(in);
  EXPECT_EQ(r.status, CycleStatus::turning_in_place);
  EXPECT_LT(r.command.left_mm_s, 0);
  EXPECT_DOUBLE_EQ(r.command.left_mm_s, -r.command.right_mm_s);
  // It keeps turning until the error is below the threshold, without overshooting the heading.
  Pose pose = in.pose;
  WheelSpeeds v = r.command;
  for (int i = 0; i < 200; ++i) {
    pose = advance(pose, v, limits);
    in.pose = pose;
    in.measured = v;
    const CycleResult next = c.cycle(in);
    v = next.command;
    if (next.status != CycleStatus::turning_in_place) break;
  }
  const double err = std::remainder(std::atan2(100, -1000) - pose.theta_rad, 2 * std::numbers::pi);
  EXPECT_LE(std::abs(err), params.turn_first_threshold_rad + 1e-9);
  EXPECT_GE(err, -1e-9) << "overshot the desired heading";
}

// In the table's corner, 190 mm from both edges, facing away: a turn on the spot is free for
// about 119 degrees counter-clockwise (then a front corner, 198 mm out, meets the right edge) and
// 29 degrees clockwise (the top edge). The target is 170 degrees clockwise. Neither way reaches
// the heading, so there is no turn first: taking the free 119 degrees (more than a quarter turn,
// the old test) left the robot facing a wall in a corridor it could no longer turn in, until the
// time limit (found by the soak).
TEST(Controller, NoTurnFirstThatCannotReachTheHeading) {
  const RobotLimits limits = eurobot_limits();
  const Pose pose{3000 - 190, 2000 - 190, std::numbers::pi};
  const auto free_turn = [&](double sign) {
    const collision::Motion m =
        collision::motion_from_wheel_speeds(pose, -sign * 100, sign * 100, limits.wheel_base_mm);
    return collision::free_distance_along(empty_table().world, m, 2 * std::numbers::pi).progress;
  };
  const double deg = std::numbers::pi / 180;
  ASSERT_NEAR(free_turn(1.0), 118.7 * deg, 0.5 * deg);  // counter-clockwise, the long way
  ASSERT_NEAR(free_turn(-1.0), 28.7 * deg, 0.5 * deg);  // clockwise, the short way
  ControllerParams params;
  Controller c(empty_table().world, limits, params);
  CycleInput in;
  in.pose = pose;
  in.target = pose.position() + Vec2{1000 * std::cos(10 * deg), 1000 * std::sin(10 * deg)};
  const CycleResult r = c.cycle(in);
  EXPECT_NE(r.status, CycleStatus::turning_in_place);
  ASSERT_GE(r.chosen, 0);  // the whole window, ranked

  // Where the turn can go through (the middle of the table), it is still taken first.
  in.pose = {1500, 1000, std::numbers::pi};
  in.target = in.pose.position() + Vec2{1000 * std::cos(10 * deg), 1000 * std::sin(10 * deg)};
  EXPECT_EQ(c.cycle(in).status, CycleStatus::turning_in_place);
}

TEST(Controller, BrakesAlongTheArcWhenNothingIsAdmissibleOrNoBudget) {
  ControllerParams params;
  params.max_checks = 0;
  const RobotLimits limits = eurobot_limits();
  Controller c(empty_table().world, limits, params);
  CycleInput in;
  in.pose = {1500, 1000, 0};
  in.measured = {400, 600};
  in.target = {2500, 1000};
  CycleResult r = c.cycle(in);
  EXPECT_EQ(r.status, CycleStatus::braking_no_budget);
  EXPECT_EQ(r.command, braking_command(in.measured, limits.wheels.max_accel_mm_s2, limits.cycle_s));

  // Facing the right border at full speed, 150 mm away: no motion in the window is admissible.
  params.max_checks = 1 << 30;
  Controller boxed(empty_table().world, limits, params);
  in.pose = {3000 - 150 - 200, 1000, 0};
  in.measured = {800, 800};
  in.target = {3500, 1000};
  r = boxed.cycle(in);
  EXPECT_EQ(r.status, CycleStatus::braking_nothing_admissible);
  EXPECT_EQ(r.command, braking_command(in.measured, limits.wheels.max_accel_mm_s2, limits.cycle_s));
}

TEST(Controller, InvalidInputBrakes) {
  ControllerParams params;
  params.ranking = Ranking::gdwa_rhc;
  Controller c(empty_table().world, eurobot_limits(), params);
  CycleInput in;
  in.pose = {1500, 1000, 0};
  in.measured = {100, 100};
  EXPECT_EQ(c.cycle(in).status, CycleStatus::invalid_input);  // no field
  in.pose.x_mm = std::nan("");
  params.ranking = Ranking::dwa;
  Controller d(empty_table().world, eurobot_limits(), params);
  const CycleResult r = d.cycle(in);
  EXPECT_EQ(r.status, CycleStatus::invalid_input);
  EXPECT_TRUE(std::isfinite(r.command.left_mm_s));
}

// Inside its margin (the grown outline overlaps the obstacle) the robot may slide along or back
// away, never close in: soak seed 8, run 69 (concave-fig1, with localisation) pivoted on one
// wheel beside the crown's corner, its grown corner turning out while its real corner closed
// in, from 14 mm to contact a cycle at a time. Here the same pose and goal, the robot driven
// ideally: with the real outline given to the controller it never comes nearer the crown than
// it started; without, it closes in (the behaviour the guard ended).
TEST(Controller, InsideTheMarginTheRealOutlineNeverClosesIn) {
  const std::string path = test::source_path("maps/concave-fig1.yaml");
  const map::Bundle b = map::build_bundle(map::load_map_file(path), path, "");
  const collision::CollisionWorld grown = collision::make_collision_world(b, "default", 10.0);
  const collision::CollisionWorld exact = collision::make_collision_world(b, "default");
  const map::Robot& r = b.map.robot;
  const RobotLimits limits{
      r.wheel_base_mm, {r.max_wheel_speed_mm_s, r.max_wheel_accel_mm_s2}, r.cycle_s};
  const Pose start{874.21, 702.02, -0.793};
  const double c0 = collision::footprint_clearance_mm(exact, start, 50.0);
  ASSERT_GT(c0, 10.0);  // outside the real margin's reach along the sides...
  ASSERT_TRUE(collision::footprint_touches(grown, start));  // ...inside it at the corner
  double least_guarded = 1e9, least_unguarded = 1e9;
  for (const bool guarded : {true, false}) {
    for (SamplerKind k : {SamplerKind::grid, SamplerKind::radial, SamplerKind::stochastic_grid,
                          SamplerKind::stochastic_radial}) {
      ControllerParams params;
      params.sampler.kind = k;
      Controller c(grown, limits, params);
      if (guarded) c.set_exact_world(&exact);
      Pose pose = start;
      WheelSpeeds v{6.0, 5.8};
      for (int i = 0; i < 60; ++i) {
        CycleInput in;
        in.pose = pose;
        in.measured = v;
        in.target = {2509, 1237};
        in.stop_at_target = true;
        v = c.cycle(in).command;
        pose = advance(pose, v, limits);
        const double clearance = collision::footprint_clearance_mm(exact, pose, 50.0);
        (guarded ? least_guarded : least_unguarded) =
            std::min(guarded ? least_guarded : least_unguarded, clearance);
        // Never nearer than the margin along a side (10 mm), however it came in.
        if (guarded) {
          EXPECT_GE(clearance, 10.0 - 1e-6) << to_string(k) << " cycle " << i;
        }
      }
    }
  }
  std::printf("real clearance: start %.2f mm, least %.2f mm with the guard, %.2f mm without\n", c0,
              least_guarded, least_unguarded);
  EXPECT_LT(least_unguarded, c0 - 1.0);
}
