// nav-bench scaling: cost against size for the four quantities a team tunes or cannot choose
// (obstacles on the table, robot vertices, samples per cycle, NF resolution), as CSV and
// log-log PNG plots, so the growth order shows as a slope.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <ostream>
#include <sstream>

#include "nav/bench/fixtures.hpp"
#include "nav/bench/machine.hpp"
#include "nav/bench/measure.hpp"
#include "nav/bench/nf_reference.hpp"
#include "nav/bench/plot.hpp"
#include "nav/cli/exit_code.hpp"
#include "nav/cli/nav_bench.hpp"
#include "nav/collision/free_distance.hpp"
#include "nav/core/atomic_file.hpp"
#include "nav/core/error.hpp"
#include "nav/planning/artefacts.hpp"
#include "nav/planning/goal_nav_function.hpp"
#include "nav/planning/nav_function.hpp"
#include "nav/planning/path_planner.hpp"
#include "tool.hpp"

namespace nav::cli {
namespace {

// A Eurobot-sized robot (maps/eurobot.yaml) for generated tables.
map::Robot builtin_robot() {
  map::Robot r;
  r.wheel_base_mm = 260;
  r.max_wheel_speed_mm_s = 800;
  r.max_wheel_accel_mm_s2 = 1500;
  r.cycle_s = 0.02;
  r.shapes = {{"default", {{-100, -140}, {140, -140}, {140, 140}, {-100, 140}}}};
  return r;
}

struct Sweeper {
  const ScalingOptions& o;
  std::ostream& err;

  bench::MeasureOptions options(int batch, double max_seconds, int warmup = 5) const {
    bench::MeasureOptions m;
    m.batch = batch;
    m.warmup = o.quick ? 1 : warmup;
    if (o.iterations > 0) {
      m.iterations = m.min_iterations = o.iterations;
    } else {
      m.iterations = o.quick ? 3 : 500;
      m.min_iterations = 3;
      m.max_seconds = o.quick ? 0 : max_seconds;
    }
    m.progress = o.quiet ? nullptr : &err;
    return m;
  }
  void note(const std::string& line) const {
    if (!o.quiet) err << "  " << line << "\n";
  }
};

std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

struct CollisionCosts {
  bench::Summary three_step, all_edges, cycle;
  std::size_t queries = 0;
};

// The collision check both ways and a radial-21 DWA cycle on one bundle's default shape.
CollisionCosts collision_costs(const Sweeper& sw, const map::Bundle& bundle) {
  CollisionCosts c;
  const collision::CollisionWorld world = collision::make_collision_world(bundle, "default");
  const std::size_t nq = sw.o.quick ? 64 : 1024;
  const auto queries = bench::random_collision_queries(world, bundle.map, nq, 7);
  c.queries = queries.size();
  c.three_step = bench::measure("three-step", sw.options(64, 1.5), [&](std::int64_t k) {
    const auto& q = queries[static_cast<std::size_t>(k) % nq];
    bench::do_not_optimize(collision::free_distance_along(world, q.motion, q.max_progress));
  });
  collision::QueryOptions all;
  all.prefilter = false;
  all.fast_filters = false;  // step 3 on every pair: the plain check
  c.all_edges = bench::measure("all-edges", sw.options(16, 1.5), [&](std::int64_t k) {
    const auto& q = queries[static_cast<std::size_t>(k) % nq];
    bench::do_not_optimize(collision::free_distance_along(world, q.motion, q.max_progress, all));
  });
  const auto inputs = bench::random_cycle_inputs(bundle, "default", sw.o.quick ? 16 : 256, 7);
  dwa::Controller controller(world, bench::robot_limits(bundle.map.robot),
                             bench::sampling_params(dwa::SamplerKind::radial, 21));
  c.cycle = bench::measure("cycle", sw.options(1, 1.5), [&](std::int64_t k) {
    bench::do_not_optimize(controller.cycle(inputs[static_cast<std::size_t>(k) % inputs.size()]));
  });
  return c;
}

constexpr const char* kCostHeader =
    "three_step_median_ns,three_step_p99_ns,all_edges_median_ns,all_edges_p99_ns,"
    "cycle_radial21_median_ns,cycle_radial21_p99_ns";

std::string cost_columns(const CollisionCosts& c) {
  return num(c.three_step.median_ns) + "," + num(c.three_step.p99_ns) + "," +
         num(c.all_edges.median_ns) + "," + num(c.all_edges.p99_ns) + "," + num(c.cycle.median_ns) +
         "," + num(c.cycle.p99_ns);
}

std::vector<bench::Series> cost_series(const std::vector<double>& x,
                                       const std::vector<CollisionCosts>& c) {
  bench::Series a{"three-step check, per query", x, {}}, b{"all-edges check, per query", x, {}},
      d{"DWA cycle, radial sampler N = 21, per cycle", x, {}};
  for (const auto& k : c) {
    a.y.push_back(k.three_step.median_ns);
    b.y.push_back(k.all_edges.median_ns);
    d.y.push_back(k.cycle.median_ns);
  }
  return {a, b, d};
}

void write_outputs(const ScalingOptions& o, const std::string& stem, const std::string& csv,
                   const bench::Plot& plot, std::ostream& out) {
  const std::string base = (std::filesystem::path(o.output_dir) / stem).string();
  write_file_atomic(base + ".csv", csv);
  bench::write_plot_png(plot, base + ".png");
  out << "wrote " << base << ".csv and " << base << ".png\n";
}

map::Robot default_only(map::Robot robot) {
  const map::RobotShape* d = robot.find_shape("default");
  const map::RobotShape shape = *d;
  robot.shapes = {shape};
  return robot;
}

// 1. Obstacles on the table.
void sweep_obstacles(const ScalingOptions& o, const Sweeper& sw, const map::Map& base,
                     std::ostream& out) {
  const std::vector<int> counts =
      o.quick ? std::vector<int>{5, 20} : std::vector<int>{5, 10, 20, 50, 100, 200};
  std::string csv = "obstacles,pieces,obstacle_edges,queries," + std::string(kCostHeader) + "\n";
  std::vector<double> x;
  std::vector<CollisionCosts> costs;
  for (int n : counts) {
    const map::Map m =
        bench::random_table(base.table, base.robot, n, static_cast<std::uint64_t>(n));
    const map::Bundle b = bench::build_bundle_of(m, m.name);
    const auto world = collision::make_collision_world(b, "default");
    costs.push_back(collision_costs(sw, b));
    x.push_back(n);
    csv += std::to_string(n) + "," + std::to_string(world.pieces.size()) + "," +
           std::to_string(world.vertices.size()) + "," + std::to_string(costs.back().queries) +
           "," + cost_columns(costs.back()) + "\n";
    sw.note("obstacles " + std::to_string(n) + " done");
  }
  bench::Plot plot{"Collision check and DWA cycle against obstacle count",
                   "obstacles on the table (count; random convex, 15-45 mm)",
                   "median CPU time per call",
                   true,
                   cost_series(x, costs),
                   {}};
  write_outputs(o, "scaling-obstacles", csv, plot, out);
}

// 2. Robot vertices: regular polygons with the base shape's circumradius (same expansion).
void sweep_robot_vertices(const ScalingOptions& o, const Sweeper& sw, const map::Map& base,
                          const std::string& source, std::ostream& out) {
  const std::vector<int> counts =
      o.quick ? std::vector<int>{4, 8} : std::vector<int>{4, 6, 8, 12, 16, 24, 32};
  const double radius = base.robot.shapes.front().circumradius_mm();
  std::string csv = "robot_vertices," + std::string(kCostHeader) + "\n";
  std::vector<double> x;
  std::vector<CollisionCosts> costs;
  for (int n : counts) {
    map::Map m = base;
    m.robot.shapes = {{"default", bench::regular_robot(n, radius)}};
    costs.push_back(collision_costs(sw, bench::build_bundle_of(m, m.name)));
    x.push_back(n);
    csv += std::to_string(n) + "," + cost_columns(costs.back()) + "\n";
    sw.note("robot vertices " + std::to_string(n) + " done");
  }
  bench::Plot plot{"Collision check and DWA cycle against robot vertices (" + source + ")",
                   "robot polygon vertices (count; regular polygon, circumradius " +
                       num(std::round(radius)) + " mm)",
                   "median CPU time per call",
                   true,
                   cost_series(x, costs),
                   {}};
  write_outputs(o, "scaling-robot-vertices", csv, plot, out);
}

// 3. Samples per cycle: window resolution N for every sampler (grid: N x N samples).
void sweep_samples(const ScalingOptions& o, const Sweeper& sw, const map::Map& base,
                   const map::Bundle& base_bundle, const std::string& source, std::ostream& out) {
  const std::vector<int> resolutions =
      o.quick ? std::vector<int>{10, 20} : std::vector<int>{10, 20, 32, 50, 71, 100};
  const collision::CollisionWorld world = collision::make_collision_world(base_bundle, "default");
  const auto inputs = bench::random_cycle_inputs(base_bundle, "default", o.quick ? 16 : 256, 7);
  std::string csv =
      "sampler,resolution,samples,collision_checks,admissible,cycle_median_ns,cycle_p90_ns,"
      "cycle_p99_ns,cycle_max_ns\n";
  std::vector<bench::Series> series;
  for (const auto kind : {dwa::SamplerKind::grid, dwa::SamplerKind::radial,
                          dwa::SamplerKind::stochastic_grid, dwa::SamplerKind::stochastic_radial}) {
    bench::Series s{std::string(dwa::to_string(kind)) + " sampler", {}, {}};
    for (int n : resolutions) {
      dwa::Controller controller(world, bench::robot_limits(base.robot),
                                 bench::sampling_params(kind, n));
      const bench::Summary t = bench::measure(
          std::string(dwa::to_string(kind)) + " N=" + std::to_string(n), sw.options(1, 1.5),
          [&](std::int64_t k) {
            bench::do_not_optimize(
                controller.cycle(inputs[static_cast<std::size_t>(k) % inputs.size()]));
          });
      const bench::CycleCounts c = bench::mean_cycle_counts(controller, inputs);
      csv += std::string(dwa::to_string(kind)) + "," + std::to_string(n) + "," + num(c.samples) +
             "," + num(c.collision_checks) + "," + num(c.admissible) + "," + num(t.median_ns) +
             "," + num(t.p90_ns) + "," + num(t.p99_ns) + "," + num(t.max_ns) + "\n";
      s.x.push_back(c.samples);
      s.y.push_back(t.p99_ns);
    }
    series.push_back(std::move(s));
    sw.note(std::string(dwa::to_string(kind)) + " sampler done");
  }
  bench::Plot plot{"DWA cycle against samples per cycle (" + source + ")",
                   "samples examined per cycle (count, mean over the states)",
                   "p99 CPU time per cycle",
                   true,
                   series,
                   {{"20 ms cycle", 20e6}, {"2 ms (a tenth of a 20 ms cycle)", 2e6}}};
  write_outputs(o, "scaling-samples", csv, plot, out);
}

// 4. NF resolution: fast marching against the 8-connected Dijkstra reference.
void sweep_nf(const ScalingOptions& o, const Sweeper& sw, const map::Map& base,
              const map::Bundle& base_bundle, const std::string& source, std::ostream& out) {
  const std::vector<double> resolutions =
      o.quick ? std::vector<double>{50, 20} : std::vector<double>{50, 20, 10, 5, 2};
  geometry::Vec2 goal;
  if (!base.goals.empty()) {
    goal = base.goals.front().pose.position();
  } else {
    goal = bench::random_cycle_inputs(base_bundle, "default", 1, 3).front().pose.position();
  }
  const auto pieces = planning::obstacle_pieces(base_bundle);
  const double radius = base_bundle.shapes.front().radius_mm;
  const planning::TangentGraph graph = planning::load_tangent_graph(base_bundle, "default");
  const std::vector<planning::KnownDistance> known = planning::graph_seeds(graph, goal);
  planning::NavFunctionOptions nf;
  nf.known = known;
  std::string csv =
      "resolution_mm,cells,free_cells,fast_marching_median_ns,fast_marching_p99_ns,"
      "fast_marching_no_sources_median_ns,fast_marching_no_sources_p99_ns,"
      "dijkstra8_median_ns,dijkstra8_p99_ns,fast_marching_ns_per_cell\n";
  const planning::NavFunctionOptions plain;
  bench::Series fmm{"fast marching (nav-map build)", {}, {}},
      plain_fmm{"fast marching without the graph nodes as sources", {}, {}},
      d8{"Dijkstra, 8-connected grid (reference)", {}, {}};
  for (double h : resolutions) {
    const auto mask =
        planning::make_free_mask(base.table.width_mm, base.table.height_mm, pieces, radius, h);
    const double cells = static_cast<double>(mask.free.size());
    double free_cells = 0;
    for (auto f : mask.free) free_cells += f;
    const auto a =
        bench::measure("fast marching " + num(h) + " mm", sw.options(1, 3.0, 1), [&](std::int64_t) {
          bench::do_not_optimize(planning::compute_nav_function(mask, goal, nf).values.data());
        });
    const auto p = bench::measure(
        "fast marching, no sources " + num(h) + " mm", sw.options(1, 3.0, 1), [&](std::int64_t) {
          bench::do_not_optimize(planning::compute_nav_function(mask, goal, plain).values.data());
        });
    const auto b =
        bench::measure("dijkstra-8 " + num(h) + " mm", sw.options(1, 3.0, 1), [&](std::int64_t) {
          bench::do_not_optimize(bench::dijkstra8_nav_function(mask, goal).data());
        });
    csv += num(h) + "," + num(cells) + "," + num(free_cells) + "," + num(a.median_ns) + "," +
           num(a.p99_ns) + "," + num(p.median_ns) + "," + num(p.p99_ns) + "," + num(b.median_ns) +
           "," + num(b.p99_ns) + "," + num(a.median_ns / cells) + "\n";
    fmm.x.push_back(cells);
    fmm.y.push_back(a.median_ns);
    plain_fmm.x.push_back(cells);
    plain_fmm.y.push_back(p.median_ns);
    d8.x.push_back(cells);
    d8.y.push_back(b.median_ns);
    sw.note("NF " + num(h) + " mm done");
  }
  bench::Plot plot{"Navigation function against grid size (" + source + ")",
                   "grid cells (count; cell size 50 ... 2 mm)",
                   "median CPU time per NF",
                   true,
                   {fmm, plain_fmm, d8},
                   {}};
  write_outputs(o, "scaling-nf-resolution", csv, plot, out);
}

}  // namespace

int run_scaling(const ScalingOptions& o, std::ostream& out, std::ostream& err) {
  return guarded("nav-bench", err, [&] {
    if (o.iterations < 0) {
      throw Error("--iterations " + std::to_string(o.iterations) +
                  ": expected >= 1 (or 0: defaults)");
    }
    std::error_code ec;
    std::filesystem::create_directories(o.output_dir, ec);
    if (!std::filesystem::is_directory(o.output_dir)) {
      throw Error("-o '" + o.output_dir + "': cannot create the directory" +
                  (ec ? ": " + ec.message() : std::string()));
    }
    const Sweeper sw{o, err};
    // The base: the given map, or a seeded random table of 20 obstacles.
    map::Map base;
    if (!o.input.empty()) {
      base = bench::load_bundle_or_map(o.input).map;
    } else {
      base = bench::random_table({3000, 2000}, builtin_robot(), 20, 20);
    }
    base.robot = default_only(base.robot);
    const map::Bundle base_bundle = bench::build_bundle_of(base, base.name);
    const std::string source = o.input.empty() ? "random table of 20 obstacles" : o.input;
    out << "nav-bench scaling: " << source << "\n"
        << bench::describe(bench::current_machine())
        << "\ntimer: CPU time of the measuring thread\n";

    sweep_obstacles(o, sw, base, out);
    sweep_robot_vertices(o, sw, base, source, out);
    sweep_samples(o, sw, base, base_bundle, source, out);
    sweep_nf(o, sw, base, base_bundle, source, out);
    return ExitCode::ok;
  });
}

}  // namespace nav::cli
