// Keil-Snoeyink against CGAL's optimal partition (Greene) and Hertel-Mehlhorn on the same seeded
// random star polygons: n = 20, 50, 100, 200, radii 50-250 mm and 200-250 mm (1 mm grid).
// After the usual table it prints the time ratio of each reference to Keil-Snoeyink.
//
//   bench_decompose [--benchmark_filter=...]   (Google Benchmark options apply)

#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "nav/geometry/decompose.hpp"
#include "random_polygons.hpp"

using nav::geometry::DecompositionMethod;
using nav::geometry::Polygon;

namespace {

constexpr int kPolygonsPerSet = 4;
struct RadiusBand {
  double min_mm, max_mm;
};
constexpr RadiusBand kBands[] = {{50, 250}, {200, 250}};

const std::vector<Polygon>& polygons(int n, int band) {
  static std::map<std::pair<int, int>, std::vector<Polygon>> cache;
  auto& set = cache[{n, band}];
  if (set.empty()) {
    nav::test::Rng rng(1000 * static_cast<unsigned>(n) + static_cast<unsigned>(band));
    for (int p = 0; p < kPolygonsPerSet; ++p) {
      set.push_back(
          nav::test::random_star(rng, {n, kBands[band].min_mm, kBands[band].max_mm, 1.0}));
    }
  }
  return set;
}

void decompose_set(benchmark::State& state, DecompositionMethod method) {
  const auto& set = polygons(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  std::size_t pieces = 0;
  for (auto _ : state) {
    pieces = 0;
    for (const Polygon& p : set) {
      auto out = nav::geometry::decompose_convex(p, method);
      pieces += out.size();
      benchmark::DoNotOptimize(out.data());
    }
  }
  state.counters["pieces"] = static_cast<double>(pieces);
  state.counters["polygons"] = kPolygonsPerSet;
}

void keil_snoeyink(benchmark::State& s) { decompose_set(s, DecompositionMethod::keil_snoeyink); }
void cgal_optimal(benchmark::State& s) { decompose_set(s, DecompositionMethod::cgal_optimal); }
void hertel_mehlhorn(benchmark::State& s) {
  decompose_set(s, DecompositionMethod::hertel_mehlhorn);
}

void sizes(benchmark::internal::Benchmark* b) {
  for (int band = 0; band < 2; ++band) {
    for (int n : {20, 50, 100, 200}) b->Args({n, band});
  }
  b->ArgNames({"n", "band"})->Unit(benchmark::kMillisecond);
}

BENCHMARK(keil_snoeyink)->Apply(sizes);
BENCHMARK(cgal_optimal)->Apply(sizes)->MinTime(0.05);
BENCHMARK(hertel_mehlhorn)->Apply(sizes);

// Console output as usual, and the real time per run kept for the ratio table.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) times_[run.benchmark_name()] = run.GetAdjustedRealTime();
  }
  void print_ratios() const {
    std::printf("\nratio of each method's time to keil-snoeyink's (same polygons, %d per set)\n",
                kPolygonsPerSet);
    std::printf("%-16s %5s  %14s  %14s  %14s  %14s\n", "radii_mm", "n", "ks_ms", "cgal/ks", "hm/ks",
                "pieces ks");
    for (int band = 0; band < 2; ++band) {
      for (int n : {20, 50, 100, 200}) {
        const std::string args = "/n:" + std::to_string(n) + "/band:" + std::to_string(band);
        const auto find = [&](const char* name) {
          auto it = times_.find(std::string(name) + args + "/min_time:0.050");
          if (it == times_.end()) it = times_.find(std::string(name) + args);
          return it == times_.end() ? -1.0 : it->second;
        };
        const double ks = find("keil_snoeyink"), cgal = find("cgal_optimal"),
                     hm = find("hertel_mehlhorn");
        if (ks <= 0) continue;
        char band_text[32];
        std::snprintf(band_text, sizeof band_text, "%g-%g", kBands[band].min_mm,
                      kBands[band].max_mm);
        std::printf("%-16s %5d  %14.4f  %14.1f  %14.2f\n", band_text, n, ks,
                    cgal > 0 ? cgal / ks : 0.0, hm > 0 ? hm / ks : 0.0);
      }
    }
  }

 private:
  std::map<std::string, double> times_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.print_ratios();
  benchmark::Shutdown();
  return 0;
}
