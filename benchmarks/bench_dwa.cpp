// The controller cycle on the Eurobot table: admissible velocities found per collision check
// (radial vs grid at equal window resolution, the paper's claim) and cycle time percentiles at
// about 400 and 2,500 samples per cycle. Seeded states: random free poses, random wheel speeds.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "nav/bench/fixtures.hpp"
#include "nav/bench/machine.hpp"
#include "nav/bench/measure.hpp"
#include "nav/collision/world.hpp"
#include "nav/dwa/controller.hpp"

using namespace nav;
using namespace nav::dwa;

namespace {

struct Scene {
  map::Bundle bundle;
  collision::CollisionWorld world;
  RobotLimits limits;
  std::vector<CycleInput> inputs;
};

const Scene& scene() {
  static const Scene s = [] {
    Scene sc;
    sc.bundle = bench::load_bundle_or_map(std::string(NAV_SOURCE_DIR) + "/maps/eurobot.yaml");
    sc.world = collision::make_collision_world(sc.bundle, "default");
    sc.limits = bench::robot_limits(sc.bundle.map.robot);
    sc.inputs = bench::random_cycle_inputs(sc.bundle, "default", 512, 2024);
    return sc;
  }();
  return s;
}

void BM_cycle(benchmark::State& state, SamplerKind kind) {
  const Scene& sc = scene();
  Controller controller(sc.world, sc.limits,
                        bench::sampling_params(kind, static_cast<int>(state.range(0))));
  std::vector<double> ns;
  ns.reserve(1 << 16);
  double samples = 0, checks = 0, admissible = 0;
  std::size_t i = 0;
  for (auto _ : state) {
    const CycleInput& in = sc.inputs[i++ % sc.inputs.size()];
    // Thread CPU time: the machines are shared, and a preempted cycle says nothing about ours.
    const double t0 = bench::thread_cpu_ns();
    const CycleResult r = controller.cycle(in);
    const double t1 = bench::thread_cpu_ns();
    benchmark::DoNotOptimize(r);
    ns.push_back(t1 - t0);
    samples += r.stats.examined;
    checks += r.stats.checks;
    admissible += r.stats.admissible;
  }
  std::sort(ns.begin(), ns.end());
  const auto pct = [&](double q) {
    return ns[static_cast<std::size_t>(q * static_cast<double>(ns.size() - 1))];
  };
  const double n = static_cast<double>(ns.size());
  state.counters["cpu_p50_us"] = pct(0.50) / 1e3;
  state.counters["cpu_p99_us"] = pct(0.99) / 1e3;
  state.counters["samples"] = samples / n;
  state.counters["checks"] = checks / n;
  state.counters["admissible_per_check"] = admissible / checks;
}

}  // namespace

BENCHMARK_CAPTURE(BM_cycle, grid, SamplerKind::grid)
    ->Arg(20)
    ->Arg(50)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_cycle, radial, SamplerKind::radial)
    ->Arg(15)
    ->Arg(20)
    ->Arg(36)
    ->Arg(43)
    ->Arg(50)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_cycle, stochastic_grid, SamplerKind::stochastic_grid)
    ->Arg(20)
    ->Arg(50)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_cycle, stochastic_radial, SamplerKind::stochastic_radial)
    ->Arg(20)
    ->Arg(36)
    ->Unit(benchmark::kMicrosecond);

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  std::printf("%s\nEurobot table, shape 'default', 512 seeded states\n",
              nav::bench::describe(nav::bench::current_machine()).c_str());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
