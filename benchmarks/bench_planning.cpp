// nav::planning on the Eurobot table (maps/eurobot.yaml, shape "default"): tangent-graph build,
// path queries with start/goal insertion, with an opponent inserted, and NF grids at 10, 5 and
// 1 mm. Run: build/planning/benchmarks/bench_planning [--benchmark_filter=...]

#include <benchmark/benchmark.h>

#include <array>
#include <cstdio>

#include "nav/bench/fixtures.hpp"
#include "nav/bench/machine.hpp"
#include "nav/planning/planning.hpp"

using namespace nav;
using geometry::Vec2;

namespace {

const map::Bundle& eurobot() {
  static const map::Bundle bundle =
      bench::load_bundle_or_map(std::string(NAV_SOURCE_DIR) + "/maps/eurobot.yaml");
  return bundle;
}

const std::vector<geometry::Polygon>& polygons() {
  static const auto p = planning::circumscribed_polygons(*eurobot().find_shape("default"));
  return p;
}

// Start/goal pairs across the table: every ordered pair of the map's goals.
std::vector<std::pair<Vec2, Vec2>> queries() {
  std::vector<std::pair<Vec2, Vec2>> q;
  for (const auto& a : eurobot().map.goals) {
    for (const auto& b : eurobot().map.goals) {
      if (a.name != b.name) q.emplace_back(a.pose.position(), b.pose.position());
    }
  }
  return q;
}

void BM_TangentGraphBuild(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(planning::build_tangent_graph(polygons()));
  const auto g = planning::build_tangent_graph(polygons());
  state.counters["nodes"] = g.node_count();
  state.counters["edges"] = static_cast<double>(g.edges.size());
}
BENCHMARK(BM_TangentGraphBuild)->Unit(benchmark::kMicrosecond);

void BM_Query(benchmark::State& state) {
  const auto graph = planning::build_tangent_graph(polygons());
  planning::PathPlanner planner(graph, eurobot().find_shape("default")->radius_mm);
  const auto q = queries();
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& [s, g] = q[k++ % q.size()];
    benchmark::DoNotOptimize(planner.plan(s, g).length_mm);
  }
}
BENCHMARK(BM_Query)->Unit(benchmark::kMicrosecond);

// The opponent moves every cycle: inserting it is part of each query.
void BM_QueryWithOpponent(benchmark::State& state) {
  const auto graph = planning::build_tangent_graph(polygons());
  planning::PathPlanner planner(graph, eurobot().find_shape("default")->radius_mm);
  const auto q = queries();
  const std::array<Vec2, 4> opponent_at = {Vec2{1500, 500}, Vec2{1100, 700}, Vec2{2000, 1400},
                                           Vec2{700, 1200}};
  std::size_t k = 0;
  for (auto _ : state) {
    const planning::MovingObstacle opponent{opponent_at[k % opponent_at.size()], 150.0, {}};
    planner.set_moving_obstacles({&opponent, 1});
    const auto& [s, g] = q[k++ % q.size()];
    benchmark::DoNotOptimize(planner.plan(s, g).length_mm);
  }
}
BENCHMARK(BM_QueryWithOpponent)->Unit(benchmark::kMicrosecond);

// NF of the goal "target" over the whole table; the free mask (per shape, shared by its goals)
// is measured apart.
void BM_FreeMask(benchmark::State& state) {
  const double h = static_cast<double>(state.range(0)) / 10.0;
  const auto pieces = planning::obstacle_pieces(eurobot());
  const double r = eurobot().find_shape("default")->radius_mm;
  for (auto _ : state) {
    benchmark::DoNotOptimize(planning::make_free_mask(3000, 2000, pieces, r, h).free.data());
  }
  state.SetLabel(std::to_string(h) + " mm");
}
BENCHMARK(BM_FreeMask)->Arg(100)->Arg(50)->Arg(10)->Unit(benchmark::kMillisecond);

void BM_NavFunction(benchmark::State& state) {
  const double h = static_cast<double>(state.range(0)) / 10.0;
  const auto pieces = planning::obstacle_pieces(eurobot());
  const double r = eurobot().find_shape("default")->radius_mm;
  const auto mask = planning::make_free_mask(3000, 2000, pieces, r, h);
  const auto graph = planning::build_tangent_graph(polygons());
  const Vec2 goal = eurobot().map.find_goal("target")->pose.position();
  const auto d = planning::node_distances(graph, goal);
  std::vector<planning::KnownDistance> known;
  for (int k = 0; k < graph.node_count(); ++k) {
    known.push_back(
        {graph.nodes[static_cast<std::size_t>(k)].position, d[static_cast<std::size_t>(k)]});
  }
  planning::NavFunctionOptions options;
  options.known = known;
  for (auto _ : state) {
    benchmark::DoNotOptimize(planning::compute_nav_function(mask, goal, options).values.data());
  }
  const double cells = static_cast<double>(mask.free.size());
  state.counters["cells"] = cells;
  state.counters["ns_per_cell"] = benchmark::Counter(
      cells * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetLabel(std::to_string(h) + " mm");
}
BENCHMARK(BM_NavFunction)->Arg(100)->Arg(50)->Arg(10)->Unit(benchmark::kMillisecond);

// With a corridor of 600 mm round the path from "start" (the build's --corridor-mm case).
void BM_NavFunctionCorridor(benchmark::State& state) {
  const double h = static_cast<double>(state.range(0)) / 10.0;
  const auto pieces = planning::obstacle_pieces(eurobot());
  const double r = eurobot().find_shape("default")->radius_mm;
  const auto mask = planning::make_free_mask(3000, 2000, pieces, r, h);
  const auto graph = planning::build_tangent_graph(polygons());
  planning::PathPlanner planner(graph, r);
  const Vec2 goal = eurobot().map.find_goal("target")->pose.position();
  const auto path = planner.plan(eurobot().map.find_goal("start")->pose.position(), goal);
  const std::vector<std::vector<Vec2>> paths = {{path.waypoints.begin(), path.waypoints.end()}};
  planning::NavFunctionOptions options;
  options.corridor_mm = 600;
  options.corridor_paths = paths;
  for (auto _ : state) {
    benchmark::DoNotOptimize(planning::compute_nav_function(mask, goal, options).values.data());
  }
  state.SetLabel(std::to_string(h) + " mm");
}
BENCHMARK(BM_NavFunctionCorridor)->Arg(10)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  std::printf("%s\n", nav::bench::describe(nav::bench::current_machine()).c_str());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
