// The feasibility check nav-run and nav-map path make once before the robot moves
// (nav/run/feasibility.hpp), on the Eurobot table (maps/eurobot.yaml, shape `default`, grown by
// the default 10 mm margin): a goal without a heading where the outline fits at every heading
// (one sample and a free turn), at some (a docking goal 20 mm above the ledge: the samples, the
// exact interval ends, the choice) and at none (15 mm above the totem: all 360 samples, each
// naming what it touches); one pose at a heading; and the whole mission check of nav-run (start
// and one headingless goal, the collision worlds built as nav-run builds them).
//
//   bench_run [--benchmark_repetitions=N] (Google Benchmark options apply)

#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>

#include "nav/bench/fixtures.hpp"
#include "nav/bench/machine.hpp"
#include "nav/collision/world.hpp"
#include "nav/run/feasibility.hpp"

namespace {

struct Setup {
  nav::map::Bundle bundle;
  nav::collision::CollisionWorld grown;
};

const Setup& setup() {
  static const Setup s = [] {
    Setup out;
    out.bundle = nav::bench::load_bundle_or_map(std::string(NAV_SOURCE_DIR) + "/maps/eurobot.yaml");
    out.grown = nav::collision::make_collision_world(out.bundle, "default",
                                                     nav::collision::kDefaultSafetyMargin_mm);
    return out;
  }();
  return s;
}

constexpr double kKeepOff_rad = 3.0 * 3.14159265358979323846 / 180.0;

void any_heading_at(benchmark::State& state, nav::geometry::Vec2 goal) {
  const Setup& s = setup();
  const nav::run::Feasibility check(s.bundle, s.grown);
  for (auto _ : state) {
    benchmark::DoNotOptimize(check.any_heading(goal, 0.3, kKeepOff_rad));
  }
}

void BM_AnyHeadingFitsEverywhere(benchmark::State& state) { any_heading_at(state, {2600, 500}); }
void BM_AnyHeadingFitsAtSome(benchmark::State& state) { any_heading_at(state, {2650, 1210}); }
void BM_AnyHeadingFitsNowhere(benchmark::State& state) { any_heading_at(state, {1500, 1040}); }

void BM_PoseAtAHeading(benchmark::State& state) {
  const Setup& s = setup();
  const nav::run::Feasibility check(s.bundle, s.grown);
  for (auto _ : state) benchmark::DoNotOptimize(check.at({1500, 1040, 1.57}));
}

// As nav-run calls it: the exact world for the start, the grown one for the goal, the check.
void BM_MissionCheckDockingGoal(benchmark::State& state) {
  const Setup& s = setup();
  nav::run::Mission mission;
  nav::run::Leg leg;
  leg.goal = {2650, 1210, 0};
  leg.final_heading = false;
  mission.legs.push_back(leg);
  const nav::run::RunParams params;
  for (auto _ : state) {
    nav::run::Mission m = mission;
    benchmark::DoNotOptimize(
        nav::run::check_mission_feasibility(s.bundle, m, {400, 500, 0}, params));
  }
}

BENCHMARK(BM_AnyHeadingFitsEverywhere)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AnyHeadingFitsAtSome)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AnyHeadingFitsNowhere)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PoseAtAHeading)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MissionCheckDockingGoal)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  std::printf("%s\n", nav::bench::describe(nav::bench::current_machine()).c_str());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
