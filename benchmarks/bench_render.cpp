// nav::render on the full Eurobot table with every layer: drawing plus encoding, per format
// and scale. The acceptance figure is PNG at 1 px/mm under 1 s; the bundle is built once,
// outside the timing (nav-render's own bundle read is timed by nav-map's benchmarks).

#include <benchmark/benchmark.h>

#include "nav/bench/fixtures.hpp"
#include "nav/planning/artefacts.hpp"
#include "nav/render/render.hpp"

namespace {

const nav::map::Bundle& eurobot() {
  static const nav::map::Bundle bundle = [] {
    nav::map::Bundle b =
        nav::bench::load_bundle_or_map(std::string(NAV_SOURCE_DIR) + "/maps/eurobot.yaml");
    nav::planning::add_planning_artefacts(b);  // tangent graphs and NF grids (nf, graph, path)
    return b;
  }();
  return bundle;
}

void BM_RenderEurobotAllLayers(benchmark::State& state) {
  const auto format = static_cast<nav::render::Format>(state.range(0));
  nav::render::RenderOptions options;
  for (const auto& layer : nav::render::available_layers()) options.layers.push_back(layer.name);
  options.px_per_mm = static_cast<double>(state.range(1)) / 10.0;
  options.goal = "target";                       // nf
  options.from = nav::geometry::Vec2{400, 500};  // path
  options.to = nav::geometry::Vec2{2600, 500};
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string out = nav::render::render_to_bytes(eurobot(), options, format);
    bytes = out.size();
    benchmark::DoNotOptimize(out.data());
  }
  const auto g = nav::render::picture_geometry(eurobot(), options);
  state.counters["width_px"] = g.width_px;
  state.counters["height_px"] = g.height_px;
  state.counters["bytes"] = static_cast<double>(bytes);
  state.SetLabel(std::string(nav::render::to_string(format)) + " at " +
                 std::to_string(options.px_per_mm).substr(0, 3) + " px/mm");
}

// Args: format (0 svg, 1 png), scale in tenths of px/mm.
BENCHMARK(BM_RenderEurobotAllLayers)
    ->Args({1, 10})
    ->Args({0, 10})
    ->Args({1, 3})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
