// Keil-Snoeyink against CGAL's optimal partition (Greene) and Hertel-Mehlhorn on the same seeded
// random star polygons: n = 20, 50, 100, 200, radii 50-250 mm and 200-250 mm (1 mm grid).
// After the usual table it prints the time ratio of each reference to Keil-Snoeyink, the pieces
// per set and how many partitions of each set fail the exact check (counted outside timing).
//
//   bench_decompose [--benchmark_filter=...]   (Google Benchmark options apply)

#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "nav/bench/machine.hpp"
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
  std::vector<std::vector<Polygon>> last(set.size());
  for (auto _ : state) {
    for (std::size_t p = 0; p < set.size(); ++p) {
      last[p] = nav::geometry::decompose_convex(set[p], method);
      benchmark::DoNotOptimize(last[p].data());
    }
  }
  // Outside the timing: pieces and how many of the partitions fail the exact check.
  std::size_t pieces = 0, invalid = 0;
  for (std::size_t p = 0; p < set.size(); ++p) {
    pieces += last[p].size();
    if (!nav::geometry::check_convex_partition(set[p], last[p]).valid) ++invalid;
  }
  state.counters["pieces"] = static_cast<double>(pieces);
  state.counters["invalid"] = static_cast<double>(invalid);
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
    for (const Run& run : runs) {
      Result& r = results_[run.benchmark_name()];
      r.ms = run.GetAdjustedCPUTime();  // CPU time: the machine is shared
      const auto pieces = run.counters.find("pieces"), invalid = run.counters.find("invalid");
      if (pieces != run.counters.end()) r.pieces = pieces->second.value;
      if (invalid != run.counters.end()) r.invalid = invalid->second.value;
    }
  }
  void print_ratios() const {
    std::printf(
        "\nratio of each method's CPU time to keil-snoeyink's (same polygons, %d per set)\n",
        kPolygonsPerSet);
    std::printf("%-10s %5s %10s %10s %8s %22s %20s\n", "radii_mm", "n", "ks_ms/set", "cgal/ks",
                "hm/ks", "pieces ks/cgal/hm", "invalid ks/cgal/hm");
    for (int band = 0; band < 2; ++band) {
      for (int n : {20, 50, 100, 200}) {
        const std::string args = "/n:" + std::to_string(n) + "/band:" + std::to_string(band);
        const auto find = [&](const char* name) {
          auto it = results_.find(std::string(name) + args + "/min_time:0.050");
          if (it == results_.end()) it = results_.find(std::string(name) + args);
          return it == results_.end() ? Result{} : it->second;
        };
        const Result ks = find("keil_snoeyink"), cgal = find("cgal_optimal"),
                     hm = find("hertel_mehlhorn");
        if (ks.ms <= 0) continue;
        char band_text[32];
        std::snprintf(band_text, sizeof band_text, "%g-%g", kBands[band].min_mm,
                      kBands[band].max_mm);
        std::printf("%-10s %5d %10.3f %10.1f %8.3f %10.0f/%4.0f/%4.0f %14.0f/%2.0f/%2.0f\n",
                    band_text, n, ks.ms, cgal.ms > 0 ? cgal.ms / ks.ms : 0.0,
                    hm.ms > 0 ? hm.ms / ks.ms : 0.0, ks.pieces, cgal.pieces, hm.pieces, ks.invalid,
                    cgal.invalid, hm.invalid);
      }
    }
  }

 private:
  struct Result {
    double ms = -1, pieces = 0, invalid = 0;
  };
  std::map<std::string, Result> results_;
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
