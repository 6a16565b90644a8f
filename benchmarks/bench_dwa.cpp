// The controller cycle on the Eurobot table: admissible velocities found per collision check
// (radial vs grid at equal window resolution, the paper's claim) and cycle time percentiles at
// about 400 and 2,500 samples per cycle, for both rankings. Seeded states: random free poses,
// random wheel speeds. Every configuration runs twice in the same run, with the fast paths
// (ControllerParams::fast_paths) and with the plain reference arithmetic, and the sampling alone
// runs too (the rest of a cycle is the ranking); the summary at the end gives the ratios.
//
// Times are thread CPU time per cycle. Each state runs kRepeats times in a row: cpu_p50/p99 are
// over every cycle (what the shared machine gave), state_p50/p99 over the states' fastest runs
// (the cost of the state itself, with the machine's noise mostly removed).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "nav/bench/fixtures.hpp"
#include "nav/bench/machine.hpp"
#include "nav/bench/measure.hpp"
#include "nav/collision/world.hpp"
#include "nav/dwa/controller.hpp"
#include "nav/dwa/grid_field.hpp"
#include "nav/planning/goal_nav_function.hpp"

using namespace nav;
using namespace nav::dwa;

namespace {

struct Scene {
  map::Bundle bundle;
  collision::CollisionWorld world;
  RobotLimits limits;
  map::NavGrid grid;  ///< NF of the goal `target`, for gdwa-rhc
  GridField field;
  std::vector<CycleInput> inputs;
};

const Scene& scene() {
  static const Scene s = [] {
    Scene sc;
    sc.bundle = bench::load_bundle_or_map(std::string(NAV_SOURCE_DIR) + "/maps/eurobot.yaml");
    sc.world = collision::make_collision_world(sc.bundle, "default");
    sc.limits = bench::robot_limits(sc.bundle.map.robot);
    sc.grid = planning::goal_nav_function(sc.bundle, "default", {2600, 500});
    sc.field.grid = &sc.grid;
    sc.inputs = bench::random_cycle_inputs(sc.bundle, "default", 512, 2024);
    for (CycleInput& in : sc.inputs) in.field = &sc.field;
    return sc;
  }();
  return s;
}

ControllerParams params_for(SamplerKind kind, int resolution, Ranking ranking, bool fast) {
  ControllerParams p = bench::sampling_params(kind, resolution);
  p.ranking = ranking;
  p.fast_paths = fast;
  return p;
}

struct Percentiles {
  double p50_us = 0, p99_us = 0, state_p50_us = 0, state_p99_us = 0, samples = 0;
};
constexpr int kRepeats = 3;
std::map<std::string, Percentiles>& summary() {
  static std::map<std::string, Percentiles> m;
  return m;
}

// Percentile counters from per-iteration thread CPU times (ns, kRepeats runs of each state in
// a row); recorded for the summary.
void report(benchmark::State& state, const std::vector<double>& ns, const std::string& key,
            double samples) {
  std::vector<double> all = ns, fastest;
  for (std::size_t i = 0; i < ns.size(); i += kRepeats) {
    fastest.push_back(*std::min_element(
        ns.begin() + static_cast<std::ptrdiff_t>(i),
        ns.begin() + static_cast<std::ptrdiff_t>(std::min(ns.size(), i + kRepeats))));
  }
  const auto pct = [](std::vector<double>& v, double q) {
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))] / 1e3;
  };
  Percentiles p;
  p.p50_us = pct(all, 0.50);
  p.p99_us = pct(all, 0.99);
  p.state_p50_us = pct(fastest, 0.50);
  p.state_p99_us = pct(fastest, 0.99);
  p.samples = samples / static_cast<double>(ns.size());
  state.counters["cpu_p50_us"] = p.p50_us;
  state.counters["cpu_p99_us"] = p.p99_us;
  state.counters["state_p50_us"] = p.state_p50_us;
  state.counters["state_p99_us"] = p.state_p99_us;
  state.counters["samples"] = p.samples;
  summary()[key + "/" + std::to_string(state.range(0))] = p;
}

void BM_cycle(benchmark::State& state, SamplerKind kind, Ranking ranking, bool fast) {
  const Scene& sc = scene();
  Controller controller(sc.world, sc.limits,
                        params_for(kind, static_cast<int>(state.range(0)), ranking, fast));
  std::vector<double> ns;
  ns.reserve(1 << 16);
  double samples = 0, checks = 0, admissible = 0;
  std::size_t i = 0;
  for (auto _ : state) {
    const CycleInput& in = sc.inputs[i++ / kRepeats % sc.inputs.size()];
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
  const double n = static_cast<double>(ns.size());
  state.counters["checks"] = checks / n;
  state.counters["admissible_per_check"] = admissible / checks;
  report(state, ns,
         std::string(to_string(ranking)) + " " + to_string(kind) + (fast ? " fast" : " ref"),
         samples);
}

// The sampling alone (window, collision checks, inferred samples) as the dwa ranking's cycle
// does it: what remains of the cycle is the ranking.
void BM_sampling(benchmark::State& state, SamplerKind kind, bool fast) {
  const Scene& sc = scene();
  SamplerConfig config;
  config.kind = kind;
  config.resolution = static_cast<int>(state.range(0));
  config.lookahead_mm = ControllerParams{}.clearance_lookahead_mm;
  config.fast_paths = fast;
  SampleSet out(sample_capacity(config));
  std::vector<double> ns;
  ns.reserve(1 << 16);
  double samples = 0;
  std::size_t i = 0;
  std::uint64_t cycle = 0;
  for (auto _ : state) {
    const CycleInput& in = sc.inputs[i++ / kRepeats % sc.inputs.size()];
    const double t0 = bench::thread_cpu_ns();
    SamplingContext ctx;
    ctx.world = &sc.world;
    ctx.pose = in.pose;
    ctx.window = dynamic_window(in.measured, sc.limits.wheels, sc.limits.cycle_s);
    ctx.wheel_base_mm = sc.limits.wheel_base_mm;
    ctx.cycle_s = sc.limits.cycle_s;
    ctx.max_accel_mm_s2 = sc.limits.wheels.max_accel_mm_s2;
    ctx.cycle_index = cycle++;
    const SampleStats st = sample_window(ctx, config, Budget{}, out);
    const double t1 = bench::thread_cpu_ns();
    benchmark::DoNotOptimize(st);
    ns.push_back(t1 - t0);
    samples += st.examined;
  }
  report(state, ns, std::string("sampling ") + to_string(kind) + (fast ? " fast" : " ref"),
         samples);
}

// Fixed iteration counts: fast and reference see the same states, each of the 512 kRepeats
// times.
constexpr int kIterations = 512 * kRepeats;

}  // namespace

#define NAV_CYCLE(name, kind, ranking, fast) \
  BENCHMARK_CAPTURE(BM_cycle, name, kind, ranking, fast)->Iterations(kIterations)
#define NAV_SAMPLING(name, kind, fast) \
  BENCHMARK_CAPTURE(BM_sampling, name, kind, fast)->Iterations(kIterations)
// ~400 and ~2,500 samples per cycle: grid 20 and 50, radial 18 and 43 (the radial count varies
// with the window's position relative to the origin); each fast, then reference.
NAV_CYCLE(grid, SamplerKind::grid, Ranking::dwa, true)->Arg(20)->Arg(50);
NAV_CYCLE(grid_ref, SamplerKind::grid, Ranking::dwa, false)->Arg(20)->Arg(50);
NAV_CYCLE(radial, SamplerKind::radial, Ranking::dwa, true)->Arg(18)->Arg(43);
NAV_CYCLE(radial_ref, SamplerKind::radial, Ranking::dwa, false)->Arg(18)->Arg(43);
NAV_SAMPLING(grid, SamplerKind::grid, true)->Arg(20);
NAV_SAMPLING(grid_ref, SamplerKind::grid, false)->Arg(20);
NAV_SAMPLING(radial, SamplerKind::radial, true)->Arg(18)->Arg(43);
NAV_SAMPLING(radial_ref, SamplerKind::radial, false)->Arg(18)->Arg(43);
NAV_CYCLE(gdwa_grid, SamplerKind::grid, Ranking::gdwa_rhc, true)->Arg(20)->Arg(50);
NAV_CYCLE(gdwa_grid_ref, SamplerKind::grid, Ranking::gdwa_rhc, false)->Arg(20)->Arg(50);
NAV_CYCLE(gdwa_radial, SamplerKind::radial, Ranking::gdwa_rhc, true)->Arg(18)->Arg(43);
NAV_CYCLE(gdwa_radial_ref, SamplerKind::radial, Ranking::gdwa_rhc, false)->Arg(18)->Arg(43);
// Radial and grid at the same window resolution (the admissible-per-check ratio), other
// resolutions, and the stochastic samplers (fast paths only).
NAV_CYCLE(radial, SamplerKind::radial, Ranking::dwa, true)->Arg(15)->Arg(20)->Arg(36)->Arg(50);
NAV_CYCLE(stochastic_grid, SamplerKind::stochastic_grid, Ranking::dwa, true)->Arg(20);
NAV_CYCLE(stochastic_radial, SamplerKind::stochastic_radial, Ranking::dwa, true)->Arg(20)->Arg(36);

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  std::printf("%s\nEurobot table, shape 'default', 512 seeded states\n",
              nav::bench::describe(nav::bench::current_machine()).c_str());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  // Fast vs reference, and the ranking's share (cycle minus sampling), from this run.
  std::printf(
      "\nthread CPU per cycle, us: p50/p99 over all cycles | over the states' fastest runs;"
      " x: reference / fast\n");
  std::printf("%-28s %7s %8s %8s | %8s %8s | %6s %6s | %6s %6s\n", "", "samples", "p50", "p99",
              "st.p50", "st.p99", "p50 x", "p99 x", "st50 x", "st99 x");
  for (const auto& [key, f] : summary()) {
    const auto pos = key.find(" fast/");
    if (pos == std::string::npos) continue;
    std::printf("%-28s %7.0f %8.1f %8.1f | %8.1f %8.1f", key.c_str(), f.samples, f.p50_us, f.p99_us,
                f.state_p50_us, f.state_p99_us);
    const auto ref = summary().find(key.substr(0, pos) + " ref/" + key.substr(pos + 6));
    if (ref != summary().end()) {
      const Percentiles& r = ref->second;
      std::printf(" | %6.2f %6.2f | %6.2f %6.2f", r.p50_us / f.p50_us, r.p99_us / f.p99_us,
                  r.state_p50_us / f.state_p50_us, r.state_p99_us / f.state_p99_us);
    }
    std::printf("\n");
  }
  for (const char* variant : {"fast", "ref"}) {
    for (const char* res : {"18", "43"}) {
      const auto c = summary().find(std::string("dwa radial ") + variant + "/" + res);
      const auto s = summary().find(std::string("sampling radial ") + variant + "/" + res);
      if (c == summary().end() || s == summary().end()) continue;
      const double rank = c->second.state_p50_us - s->second.state_p50_us;
      std::printf("dwa radial %s/%s: ranking ~%.1f us of the %.1f us median state (%.0f %%)\n",
                  variant, res, rank, c->second.state_p50_us,
                  100.0 * rank / c->second.state_p50_us);
    }
  }
  return 0;
}
