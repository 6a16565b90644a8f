// The controller cycle on the Eurobot table: admissible velocities found per collision check
// (radial vs grid at equal window resolution, the paper's claim) and cycle time percentiles at
// about 400 and 2,500 samples per cycle. Seeded states: random free poses, random wheel speeds.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <numbers>
#include <random>
#include <thread>
#include <vector>

#include "nav/collision/world.hpp"
#include "nav/dwa/controller.hpp"
#include "nav/geometry/expansion.hpp"
#include "nav/map/build.hpp"
#include "nav/map/load.hpp"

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
    const std::string path = std::string(NAV_SOURCE_DIR) + "/maps/eurobot.yaml";
    sc.bundle = map::build_bundle(map::load_map_file(path), path, "");
    sc.world = collision::make_collision_world(sc.bundle, "default");
    const map::Robot& r = sc.bundle.map.robot;
    sc.limits = {r.wheel_base_mm, {r.max_wheel_speed_mm_s, r.max_wheel_accel_mm_s2}, r.cycle_s};
    std::mt19937_64 rng(2024);
    std::uniform_real_distribution<double> x(0, 3000), y(0, 2000), th(-3.14, 3.14), v(-800, 800);
    const auto& shape = *sc.bundle.find_shape("default");
    while (sc.inputs.size() < 512) {
      const geometry::Vec2 p{x(rng), y(rng)};
      bool clear = true;
      for (const auto& e : shape.pieces) clear = clear && !geometry::inside_expanded(e.expanded, p);
      if (!clear) continue;
      CycleInput in;
      const double heading = th(rng);
      in.pose = {p.x, p.y, heading};
      // Targets ahead of the robot, so the cycle samples instead of turning in place.
      in.target = {p.x + 500 * std::cos(heading + 0.3), p.y + 500 * std::sin(heading + 0.3)};
      in.measured = {v(rng), v(rng)};
      sc.inputs.push_back(in);
    }
    return sc;
  }();
  return s;
}

double thread_cpu_ns() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e9 * static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec);
}

ControllerParams params_for(SamplerKind kind, int resolution) {
  ControllerParams p;
  p.sampler.kind = kind;
  p.sampler.resolution = resolution;
  p.turn_first_threshold_rad = 1e9;
  return p;
}

void BM_cycle(benchmark::State& state, SamplerKind kind) {
  const Scene& sc = scene();
  Controller controller(sc.world, sc.limits, params_for(kind, static_cast<int>(state.range(0))));
  std::vector<double> ns;
  ns.reserve(1 << 16);
  double samples = 0, checks = 0, admissible = 0;
  std::size_t i = 0;
  for (auto _ : state) {
    const CycleInput& in = sc.inputs[i++ % sc.inputs.size()];
    // Thread CPU time: the machines are shared, and a preempted cycle says nothing about ours.
    const double t0 = thread_cpu_ns();
    const CycleResult r = controller.cycle(in);
    const double t1 = thread_cpu_ns();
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
  std::printf("machine: %u hardware threads; Eurobot table, shape 'default', 512 seeded states\n",
              std::thread::hardware_concurrency());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
