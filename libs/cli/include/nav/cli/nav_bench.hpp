#pragma once
// nav-bench: performance figures a team measures on its own robot computer to choose sampler,
// budget and NF resolution. The app's main() only forwards to nav_bench_main; tests call the
// same functions with argument arrays and string streams.

#include <cstdint>
#include <iosfwd>
#include <string>

#include "nav/collision/world.hpp"

namespace nav::cli {

struct BenchOptions {
  std::string benchmark;  ///< collision, samplers, cycle, graph, nf or decompose
  std::string input;      ///< bundle directory or tablenav-map/1 file
  std::string shape = "default";
  bool json = false;
  std::string output;               ///< non-empty: write the report (text or JSON) here, atomically
  int iterations = 0;               ///< timed iterations per result; 0: each result's default
  int warmup = -1;                  ///< untimed iterations first; < 0: each result's default
  std::uint64_t seed = 1;           ///< seeds the random poses, speeds and query pairs
  int resolution = 21;              ///< samplers, cycle: window resolution N
  std::string sampling = "radial";  ///< cycle: the sampler
  /// cycle: the outline the controller checks is grown by this (mm), nav-run's default.
  double safety_margin_mm = collision::kDefaultSafetyMargin_mm;
  int robots = 0;               ///< cycle: tracked robots moving round each state (0-4)
  double resolution_mm = 10.0;  ///< nf: cell size
  std::string goal;             ///< nf, cycle (gdwa-rhc): goal name; empty: the first goal
  bool quiet = false;           ///< no progress bar
};

/// One `nav-bench BENCHMARK INPUT` run: text table or one JSON document
/// (docs/nav-bench.schema.json) on `out` (or in options.output); progress bars and errors on `err`;
/// exit 0 or 2.
int run_bench(const BenchOptions& options, std::ostream& out, std::ostream& err);

struct ScalingOptions {
  std::string input;  ///< optional bundle or map for the robot-vertex and NF sweeps
  std::string output_dir = "nav-bench-scaling";
  int iterations = 0;  ///< timed iterations per point; 0: defaults (time-capped)
  bool quick = false;  ///< two sizes per sweep, few iterations (tests, a first look)
  bool quiet = false;
};

/// `nav-bench scaling`: sweeps obstacle count, robot vertices, samples per cycle and NF
/// resolution; writes one CSV and one PNG per sweep into output_dir (atomically each).
int run_scaling(const ScalingOptions& options, std::ostream& out, std::ostream& err);

/// Parses `nav-bench` arguments (argv[0] is the program name) and runs the subcommand.
int nav_bench_main(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace nav::cli
