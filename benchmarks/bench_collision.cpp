// Collision check per query on the Eurobot table (maps/eurobot.yaml, shape `default`): the
// three-step check, the same exact check on every edge (no steps 1-2), and a sampled-footprint
// check as costmap planners do it (31 poses along the motion, first touching pose wins), and
// with two opponents: as today's standing 16-gons, and as discs moving at 1 m/s checked in 8
// time slices (moving_discs.hpp; each query's motion taken at constant speed over 1 s). The
// queries are 4096 seeded random dynamic-window samples from free poses: wheel speeds within the
// map's limits, maximum progress v·T + v²/(2a) (the arc the dynamic window admits). One
// iteration is one query; the table after the run gives the median of the repetitions' CPU time
// per query and the ratios.
//
//   bench_collision [--benchmark_repetitions=N] (Google Benchmark options apply)

#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "nav/bench/fixtures.hpp"
#include "nav/bench/machine.hpp"
#include "nav/collision/free_distance.hpp"
#include "nav/collision/motion.hpp"
#include "nav/collision/moving_discs.hpp"
#include "nav/collision/world.hpp"

namespace {

using nav::bench::CollisionQuery;

struct Setup {
  nav::map::Bundle bundle;
  nav::collision::CollisionWorld world;
  std::vector<CollisionQuery> queries;
  /// Two opponents per query, 300-700 mm from its start, 1 m/s in seeded random directions.
  std::vector<std::array<nav::collision::MovingDisc, 2>> discs;
  std::vector<std::array<std::array<nav::geometry::Vec2, 16>, 2>> disc_polygons;
};

const Setup& setup() {
  static const Setup s = [] {
    Setup out;
    out.bundle = nav::bench::load_bundle_or_map(std::string(NAV_SOURCE_DIR) + "/maps/eurobot.yaml");
    out.world = nav::collision::make_collision_world(out.bundle, "default");
    out.queries = nav::bench::random_collision_queries(out.world, out.bundle.map, 4096, 4242);
    std::mt19937_64 rng(16);
    std::uniform_real_distribution<double> angle(-3.141592653589793, 3.141592653589793);
    std::uniform_real_distribution<double> dist(300.0, 700.0);
    for (const CollisionQuery& q : out.queries) {
      auto& d = out.discs.emplace_back();
      auto& poly = out.disc_polygons.emplace_back();
      for (std::size_t k = 0; k < 2; ++k) {
        const double a = angle(rng), r = dist(rng), heading = angle(rng);
        d[k].center_mm =
            q.motion.start.position() + nav::geometry::Vec2{r * std::cos(a), r * std::sin(a)};
        d[k].radius_mm = 150.0;
        d[k].velocity_mm_s = {1000.0 * std::cos(heading), 1000.0 * std::sin(heading)};
        nav::collision::disc_polygon(d[k].center_mm, d[k].radius_mm, 16, poly[k]);
      }
    }
    return out;
  }();
  return s;
}

void three_step(benchmark::State& state) {
  const Setup& s = setup();
  std::size_t i = 0;
  for (auto _ : state) {
    const CollisionQuery& q = s.queries[i++ & 4095];
    benchmark::DoNotOptimize(
        nav::collision::free_distance_along(s.world, q.motion, q.max_progress));
  }
}

// The same check without the fast filters (QueryOptions::fast_filters = false).
void three_step_plain(benchmark::State& state) {
  const Setup& s = setup();
  nav::collision::QueryOptions options;
  options.fast_filters = false;
  std::size_t i = 0;
  for (auto _ : state) {
    const CollisionQuery& q = s.queries[i++ & 4095];
    benchmark::DoNotOptimize(
        nav::collision::free_distance_along(s.world, q.motion, q.max_progress, options));
  }
}

void all_edges(benchmark::State& state) {
  const Setup& s = setup();
  nav::collision::QueryOptions options;
  options.prefilter = false;
  options.fast_filters = false;  // step 3 on every pair, as the plain check does it
  std::size_t i = 0;
  for (auto _ : state) {
    const CollisionQuery& q = s.queries[i++ & 4095];
    benchmark::DoNotOptimize(
        nav::collision::free_distance_along(s.world, q.motion, q.max_progress, options));
  }
}

void footprint_31(benchmark::State& state) {
  const Setup& s = setup();
  std::size_t i = 0;
  for (auto _ : state) {
    const CollisionQuery& q = s.queries[i++ & 4095];
    double free = q.max_progress;
    for (int k = 0; k <= 30; ++k) {
      const double p = q.max_progress * k / 30;
      if (nav::collision::footprint_touches(s.world, nav::collision::pose_after(q.motion, p))) {
        free = p;
        break;
      }
    }
    benchmark::DoNotOptimize(free);
  }
}

// Today's way to give two opponents: standing 16-gons in QueryOptions::moving.
void two_standing_polygons(benchmark::State& state) {
  const Setup& s = setup();
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & 4095;
    const CollisionQuery& q = s.queries[k];
    const nav::collision::MovingObstacle moving[2] = {{s.disc_polygons[k][0]},
                                                      {s.disc_polygons[k][1]}};
    nav::collision::QueryOptions options;
    options.moving = moving;
    benchmark::DoNotOptimize(
        nav::collision::free_distance_along(s.world, q.motion, q.max_progress, options));
  }
}

// The same two as discs moving at 1 m/s: the static check plus 8 time slices of capsules.
void two_moving_discs(benchmark::State& state) {
  const Setup& s = setup();
  static const nav::collision::MovingDiscCheck check(s.world);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & 4095;
    const CollisionQuery& q = s.queries[k];
    const nav::collision::MotionTiming timing{q.max_progress, 0.0, 1.0};
    benchmark::DoNotOptimize(nav::collision::free_distance_with_discs(
        s.world, check, q.motion, q.max_progress, timing, s.discs[k]));
  }
}

BENCHMARK(three_step)->Repetitions(9)->ReportAggregatesOnly(true);
BENCHMARK(two_standing_polygons)->Repetitions(9)->ReportAggregatesOnly(true);
BENCHMARK(two_moving_discs)->Repetitions(9)->ReportAggregatesOnly(true);
BENCHMARK(three_step_plain)->Repetitions(9)->ReportAggregatesOnly(true);
BENCHMARK(all_edges)->Repetitions(9)->ReportAggregatesOnly(true);
BENCHMARK(footprint_31)->Repetitions(9)->ReportAggregatesOnly(true);

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      if (run.run_type == Run::RT_Aggregate && run.aggregate_name == "median") {
        median_ns_[run.run_name.function_name] = run.GetAdjustedCPUTime();  // ns (default unit)
      }
    }
  }
  void print_ratios() const {
    const auto get = [&](const char* name) {
      const auto it = median_ns_.find(name);
      return it == median_ns_.end() ? -1.0 : it->second;
    };
    const double t3 = get("three_step"), tp = get("three_step_plain"), ta = get("all_edges"),
                 tf = get("footprint_31");
    if (t3 <= 0) return;
    // How often each outcome occurs in the query set (outside timing).
    const Setup& s = setup();
    int contact = 0;
    for (const CollisionQuery& q : s.queries) {
      const auto r = nav::collision::free_distance_along(s.world, q.motion, q.max_progress);
      contact += r.status == nav::collision::CollisionStatus::contact;
    }
    std::printf("\nmedian CPU ns per query (%zu queries, %d of them stopped by a contact)\n",
                s.queries.size(), contact);
    std::printf("  three-step check        %9.1f\n", t3);
    std::printf("  without fast filters    %9.1f   %.2fx the three-step time\n", tp, tp / t3);
    std::printf("  all edges, exact        %9.1f   %.1fx the three-step time\n", ta, ta / t3);
    std::printf("  footprint, 31 poses     %9.1f   %.1fx the three-step time\n", tf, tf / t3);
    const double ts = get("two_standing_polygons"), tm = get("two_moving_discs");
    std::printf("  + 2 standing 16-gons    %9.1f   %.2fx the three-step time\n", ts, ts / t3);
    std::printf("  + 2 moving discs, K=8   %9.1f   %.2fx the three-step time\n", tm, tm / t3);
  }

 private:
  std::map<std::string, double> median_ns_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  std::printf("%s\n", nav::bench::describe(nav::bench::current_machine()).c_str());
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.print_ratios();
  benchmark::Shutdown();
  return 0;
}
