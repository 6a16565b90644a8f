#include <CLI/CLI.hpp>

#include <ostream>
#include <string>

#include "nav/cli/exit_code.hpp"
#include "nav/cli/nav_bench.hpp"
#include "tool.hpp"

namespace nav::cli {
namespace {

struct Subcommand {
  const char* name;
  const char* help;
};

constexpr Subcommand kSubcommands[] = {
    {"collision",
     "One call: the three-step arc collision check of a random dynamic-window sample from a "
     "free pose (4,096 seeded queries). References in the same run: the same exact check on "
     "every edge (all-edges) and a 31-pose sampled footprint check."},
    {"samplers",
     "One call: sampling one dynamic window (admissibility of every sample) with each of the "
     "four samplers at --resolution, over 512 seeded states. Reference: the grid sampler. "
     "Counts: samples, collision checks and admissible velocities per call and per check."},
    {"cycle",
     "One call: a whole controller cycle (sampling, collision checks, ranking) with "
     "--sampling at --resolution, for the dwa and gdwa-rhc rankings, over 512 seeded states. "
     "Counts: samples and checks per cycle, p99 as a share of the map's cycle_s."},
    {"graph",
     "Tangent-graph build for --shape, then shortest-path queries between 64 seeded pairs of "
     "free positions, without and with a moving 150 mm opponent inserted per query."},
    {"nf",
     "Navigation function of --goal at --resolution-mm over the whole table: the free mask, "
     "fast marching (what nav-map build runs: the tangent-graph nodes as secondary sources), the "
     "same without the sources, and the reference Dijkstra on the 8-connected grid; counts "
     "include how much longer the 8-connected distances are."},
#if NAV_OFFLINE_TOOLS
    {"decompose",
     "Convex decomposition of every obstacle of the map: Keil-Snoeyink (what nav-map build "
     "runs) against the references CGAL optimal partition and Hertel-Mehlhorn; pieces and "
     "invalid partitions (exact check) per method."},
#endif
};

#if NAV_OFFLINE_TOOLS
constexpr const char* kInputHelp =
    "bundle directory (nav-map build -o) or map file (tablenav-map/1 YAML, built in memory first)";
constexpr const char* kExamples =
    "  nav-bench cycle maps/eurobot.yaml --sampling radial --resolution 21\n"
    "  nav-bench collision BUNDLE_DIR --json -o collision.json\n"
    "  nav-bench scaling maps/eurobot.yaml -o scaling/\n";
#else
// The robot's build (NAV_OFFLINE_TOOLS=OFF): no CGAL, so no map YAML, no decompose (its
// references are CGAL's) and no scaling (it builds bundles of random tables).
constexpr const char* kInputHelp = "bundle directory (nav-map build -o, on the laptop)";
constexpr const char* kExamples =
    "  nav-bench cycle BUNDLE_DIR --sampling radial --resolution 21\n"
    "  nav-bench collision BUNDLE_DIR --json -o collision.json\n"
    "This runtime-only build (NAV_OFFLINE_TOOLS=OFF) has no decompose and scaling subcommands "
    "and reads bundle directories only: those need CGAL, which stays on the laptop "
    "(tablenav-tools).\n";
constexpr const char* kOfflineOnly[] = {"decompose", "scaling"};
#endif

}  // namespace

int nav_bench_main(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  CLI::App app{
      "nav-bench: timing figures of the navigation stack on this computer, to choose sampler, "
      "collision budget and NF resolution for the robot's control cycle.\n"
      "Each benchmark warms up, then times repeated calls in CPU time of its thread (a "
      "preempted call does not count against the code) and prints the median, p90, p99 and max "
      "per call, the machine (CPU, cores, load average: the machine may be shared), ratios to "
      "the in-run reference (> 1: faster than it) and what a call counts. Short calls are timed "
      "in batches: percentiles are then over batch means. Runs over a second show a progress "
      "bar on stderr.\n"
      "Examples:\n" +
          std::string(kExamples) + "Exit codes: 0 done, 2 bad input or usage.",
      "nav-bench"};
  app.require_subcommand(1, 1);

  BenchOptions o;
  std::vector<CLI::App*> benches;
  for (const Subcommand& s : kSubcommands) {
    CLI::App* cmd = app.add_subcommand(s.name, s.help);
    cmd->add_option("INPUT", o.input, kInputHelp)->required();
    cmd->add_flag("--json", o.json,
                  "print one JSON document (schema: docs/nav-bench.schema.json): machine, "
                  "results [{name, median_ns, p90_ns, p99_ns, max_ns, iterations, batch}], "
                  "ratios [{name, reference, speedup}], counts");
    cmd->add_option("-o,--output", o.output,
                    "write the report (text, or JSON with --json) to this file, atomically "
                    "(a temporary file renamed), instead of stdout");
    cmd->add_option("--iterations", o.iterations,
                    "timed iterations per result, exactly; default: each result's own (up to "
                    "2,000), fewer when they would take more than a few CPU seconds");
    cmd->add_option("--warmup", o.warmup,
                    "untimed iterations before the timed ones; default: each result's own")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--seed", o.seed, "seed of the random poses, wheel speeds and query pairs")
        ->capture_default_str();
    cmd->add_flag("-q,--quiet", o.quiet, "no progress bar");
    if (std::string(s.name) != "decompose") {
      cmd->add_option("--shape", o.shape, "robot shape name")->capture_default_str();
    }
    if (std::string(s.name) == "samplers" || std::string(s.name) == "cycle") {
      cmd->add_option("--resolution", o.resolution,
                      "window resolution N, 2 ... 200: the grid samples N x N wheel-speed pairs; "
                      "radial rays are spaced alike (about 2N rays)")
          ->capture_default_str();
    }
    if (std::string(s.name) == "cycle") {
      cmd->add_option("--sampling", o.sampling,
                      "sampler: grid, radial, stochastic-grid or stochastic-radial")
          ->capture_default_str();
      cmd->add_option("--margin-mm", o.safety_margin_mm,
                      "safety margin: the controller checks the outline grown by this, as nav-run "
                      "does (0: the exact outline)")
          ->capture_default_str();
      cmd->add_option("--robots", o.robots,
                      "tracked robots (0-4) moving round each state, checked as moving discs "
                      "as nav-run does with --sensors (each also turned round for 0.5 s: 2 N "
                      "discs)")
          ->capture_default_str();
    }
    if (std::string(s.name) == "nf") {
      cmd->add_option("--resolution-mm", o.resolution_mm,
                      "NF cell size in mm (a 3000 x 2000 mm table at 10 mm is 60,000 cells)")
          ->capture_default_str();
    }
    if (std::string(s.name) == "nf" || std::string(s.name) == "cycle") {
      cmd->add_option("--goal", o.goal,
                      "goal name from the map (default: the first goal; the table centre when "
                      "the map has none)");
    }
    benches.push_back(cmd);
  }

#if NAV_OFFLINE_TOOLS
  ScalingOptions so;
  CLI::App* scaling = app.add_subcommand(
      "scaling",
      "Sweeps that show the growth order: obstacle count (seeded random tables of 5 ... 200 "
      "obstacles), robot vertices (regular 4 ... 32-gons), samples per cycle (100 ... 10,000, "
      "every sampler) and NF resolution (50 ... 2 mm). Writes scaling-obstacles, "
      "scaling-robot-vertices, scaling-samples and scaling-nf-resolution as .csv (with a header "
      "line) and .png (log-log plots, axes with units) into --output, each atomically.");
  scaling->add_option("INPUT", so.input,
                      "bundle directory or map file whose table, obstacles, robot limits and "
                      "first goal the robot-vertex, samples and NF sweeps use (default: a seeded "
                      "random table of 20 obstacles and a Eurobot-sized robot)");
  scaling->add_option("-o,--output", so.output_dir, "directory for the CSV and PNG files")
      ->capture_default_str();
  scaling->add_option("--iterations", so.iterations,
                      "timed iterations per point, exactly; default: up to 500 per point, fewer "
                      "for slow points");
  scaling->add_flag("--quick", so.quick, "two sizes per sweep and few iterations (a smoke test)");
  scaling->add_flag("-q,--quiet", so.quiet, "no progress lines");
#else
  for (const char* name : kOfflineOnly) {
    if (argc >= 2 && std::string(argv[1]) == name) {
      err << "nav-bench: error: '" << name
          << "' is not in this runtime-only build (NAV_OFFLINE_TOOLS=OFF: no CGAL on the "
             "robot); run it with the laptop's nav-bench (tablenav-tools)\n";
      return static_cast<int>(ExitCode::bad_input);
    }
  }
#endif

  // An unknown subcommand is named as such (CLI11 would only say that one is required).
  bool known =
      argc < 2 || argv[1][0] == '-' || (NAV_OFFLINE_TOOLS && std::string(argv[1]) == "scaling");
  for (const Subcommand& s : kSubcommands) known = known || std::string(argv[1]) == s.name;
  if (!known) {
    err << "nav-bench: error: unknown benchmark '" << argv[1]
        << "': expected collision, samplers, cycle, graph, nf, decompose or scaling (see "
           "nav-bench --help)\n";
    return code(ExitCode::bad_input);
  }
  if (const auto rc = parse_command_line(app, argc, argv, out, err)) return *rc;
#if NAV_OFFLINE_TOOLS
  if (scaling->parsed()) return run_scaling(so, out, err);
#endif
  for (CLI::App* cmd : benches) {
    if (cmd->parsed()) {
      o.benchmark = cmd->get_name();
      return run_bench(o, out, err);
    }
  }
  return code(ExitCode::bad_input);
}

}  // namespace nav::cli
