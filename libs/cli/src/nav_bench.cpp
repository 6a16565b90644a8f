#include "nav/cli/nav_bench.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <ostream>
#include <random>
#include <span>

#include "nav/bench/fixtures.hpp"
#include "nav/bench/measure.hpp"
#include "nav/bench/nf_reference.hpp"
#include "nav/bench/plot.hpp"
#include "nav/cli/exit_code.hpp"
#include "nav/collision/free_distance.hpp"
#include "nav/collision/moving_discs.hpp"
#include "nav/core/atomic_file.hpp"
#include "nav/core/error.hpp"
#include "nav/dwa/grid_field.hpp"
#include "nav/dwa/sampler.hpp"
#include "nav/geometry/decompose.hpp"
#include "nav/planning/artefacts.hpp"
#include "nav/planning/goal_nav_function.hpp"
#include "nav/planning/nav_function.hpp"
#include "nav/planning/path_planner.hpp"
#include "nav_bench_report.hpp"
#include "tool.hpp"

namespace nav::cli {

namespace bench_detail {

struct Plan {
  int iterations, warmup, batch;
  double max_seconds;
};

bench::MeasureOptions measure_options(const BenchOptions& o, std::ostream& err, Plan plan) {
  bench::MeasureOptions m;
  m.batch = plan.batch;
  m.warmup = o.warmup >= 0 ? o.warmup : plan.warmup;
  if (o.iterations > 0) {
    m.iterations = o.iterations;  // asked for: exactly that many, however long
    m.min_iterations = o.iterations;
  } else {
    m.iterations = plan.iterations;
    m.max_seconds = plan.max_seconds;
  }
  m.progress = o.quiet ? nullptr : &err;
  return m;
}

const map::ShapeGeometry& shape_of(const map::Bundle& bundle, const std::string& name) {
  const map::ShapeGeometry* s = bundle.find_shape(name);
  if (s == nullptr) {
    std::string names;
    for (const auto& x : bundle.shapes) names += (names.empty() ? "" : ", ") + x.shape;
    throw Error("--shape '" + name + "': the bundle has the robot shapes " + names);
  }
  return *s;
}

void collision(const BenchOptions& o, const map::Bundle& bundle, Report& r, std::ostream& err) {
  const collision::CollisionWorld world = collision::make_collision_world(bundle, o.shape);
  constexpr std::size_t kQueries = 4096;
  const auto queries = bench::random_collision_queries(world, bundle.map, kQueries, o.seed);
  const Plan plan{2000, 50, 64, 3.0};
  r.results.push_back(
      bench::measure("three-step", measure_options(o, err, plan), [&](std::int64_t k) {
        const auto& q = queries[static_cast<std::size_t>(k) % kQueries];
        bench::do_not_optimize(collision::free_distance_along(world, q.motion, q.max_progress));
      }));
  collision::QueryOptions all_edges;
  all_edges.prefilter = false;
  all_edges.fast_filters = false;  // step 3 on every pair: the plain check
  r.results.push_back(
      bench::measure("all-edges", measure_options(o, err, plan), [&](std::int64_t k) {
        const auto& q = queries[static_cast<std::size_t>(k) % kQueries];
        bench::do_not_optimize(
            collision::free_distance_along(world, q.motion, q.max_progress, all_edges));
      }));
  r.results.push_back(bench::measure(
      "footprint-31-poses", measure_options(o, err, {plan.iterations, 10, 16, 3.0}),
      [&](std::int64_t k) {
        const auto& q = queries[static_cast<std::size_t>(k) % kQueries];
        double free = q.max_progress;
        for (int i = 0; i <= 30; ++i) {
          const double p = q.max_progress * i / 30;
          if (collision::footprint_touches(world, collision::pose_after(q.motion, p))) {
            free = p;
            break;
          }
        }
        bench::do_not_optimize(free);
      }));
  r.add_ratio("three-step", "all-edges");
  r.add_ratio("three-step", "footprint-31-poses");
  int contact = 0;
  for (const auto& q : queries) {
    contact += collision::free_distance_along(world, q.motion, q.max_progress).status ==
               collision::CollisionStatus::contact;
  }
  r.counts_note = "one call is one arc query of a random dynamic-window sample from a free pose";
  r.counts = {{"queries", static_cast<double>(kQueries)},
              {"queries_stopped_by_contact", contact},
              {"pieces", static_cast<double>(world.pieces.size())},
              {"obstacle_edges", static_cast<double>(world.vertices.size())},
              {"robot_vertices", static_cast<double>(world.robot.size())}};
}

void samplers(const BenchOptions& o, const map::Bundle& bundle, Report& r, std::ostream& err) {
  const collision::CollisionWorld world = collision::make_collision_world(bundle, o.shape);
  const auto inputs = bench::random_cycle_inputs(bundle, o.shape, 512, o.seed);
  const dwa::RobotLimits limits = bench::robot_limits(bundle.map.robot);
  const auto context_of = [&](const dwa::CycleInput& in, std::uint64_t k) {
    dwa::SamplingContext c;
    c.world = &world;
    c.pose = in.pose;
    c.window = dwa::dynamic_window(in.measured, limits.wheels, limits.cycle_s);
    c.wheel_base_mm = limits.wheel_base_mm;
    c.cycle_s = limits.cycle_s;
    c.max_accel_mm_s2 = limits.wheels.max_accel_mm_s2;
    c.cycle_index = k;
    return c;
  };
  r.counts_note = "per call, means over the seeded states: one call samples one dynamic window";
  for (const auto kind : {dwa::SamplerKind::grid, dwa::SamplerKind::radial,
                          dwa::SamplerKind::stochastic_grid, dwa::SamplerKind::stochastic_radial}) {
    dwa::SamplerConfig config;
    config.kind = kind;
    config.resolution = o.resolution;
    dwa::SampleSet set(dwa::sample_capacity(config));
    const dwa::Budget budget;
    const std::string name = dwa::to_string(kind);
    r.results.push_back(
        bench::measure(name, measure_options(o, err, {2000, 20, 1, 3.0}), [&](std::int64_t k) {
          const auto& in = inputs[static_cast<std::size_t>(k) % inputs.size()];
          set.clear();
          bench::do_not_optimize(dwa::sample_window(context_of(in, static_cast<std::uint64_t>(k)),
                                                    config, budget, set));
        }));
    double examined = 0, checks = 0, admissible = 0;
    for (std::size_t k = 0; k < inputs.size(); ++k) {
      set.clear();
      const dwa::SampleStats s = dwa::sample_window(context_of(inputs[k], k), config, budget, set);
      examined += s.examined;
      checks += s.checks;
      admissible += s.admissible;
    }
    const double n = static_cast<double>(inputs.size());
    r.counts.push_back({name + ".samples", examined / n});
    r.counts.push_back({name + ".collision_checks", checks / n});
    r.counts.push_back({name + ".admissible", admissible / n});
    r.counts.push_back({name + ".admissible_per_check", checks > 0 ? admissible / checks : 0.0});
  }
  for (const char* name : {"radial", "stochastic-grid", "stochastic-radial"}) {
    r.add_ratio(name, "grid");
  }
  r.counts.push_back({"resolution", o.resolution});
  r.counts.push_back({"states", static_cast<double>(inputs.size())});
}

geometry::Vec2 goal_of(const BenchOptions& o, const map::Bundle& bundle) {
  if (!o.goal.empty()) {
    const map::Goal* g = bundle.map.find_goal(o.goal);
    if (g == nullptr) {
      std::string names;
      for (const auto& x : bundle.map.goals) names += (names.empty() ? "" : ", ") + x.name;
      throw Error("--goal '" + o.goal + "': the map has the goals " +
                  (names.empty() ? std::string("(none)") : names));
    }
    return g->pose.position();
  }
  if (!bundle.map.goals.empty()) return bundle.map.goals.front().pose.position();
  return {bundle.map.table.width_mm / 2, bundle.map.table.height_mm / 2};
}

void cycle(const BenchOptions& o, const map::Bundle& bundle, Report& r, std::ostream& err) {
  const auto kind = dwa::parse_sampler_kind(o.sampling);
  const map::ShapeGeometry& shape = shape_of(bundle, o.shape);
  if (!(o.safety_margin_mm >= 0.0)) throw Error("--margin-mm: expected a number of mm >= 0");
  const collision::CollisionWorld world =
      collision::make_collision_world(bundle, o.shape, o.safety_margin_mm);
  auto inputs = bench::random_cycle_inputs(bundle, o.shape, 512, o.seed);
  const dwa::RobotLimits limits = bench::robot_limits(bundle.map.robot);
  // --robots N: tracked robots as nav-run hands them on (moving discs), seeded around each
  // state: 400-900 mm away, 150 mm plus 20-40 mm of uncertainty, at 200-600 mm/s; each also
  // turned round (nav::run::LegInput::turned), so the check follows 2 N discs.
  if (o.robots < 0 || o.robots > 4) throw Error("--robots: expected 0 to 4");
  const collision::MovingDiscCheck disc_check(collision::make_collision_world(bundle, o.shape));
  std::vector<std::array<collision::MovingDisc, 8>> discs(inputs.size());
  std::mt19937_64 rng(o.seed ^ 0x0DD15C5ULL);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (std::size_t i = 0; i < inputs.size() && o.robots > 0; ++i) {
    for (int j = 0; j < o.robots; ++j) {
      const double a = 2.0 * std::numbers::pi * unit(rng), d = 400.0 + 500.0 * unit(rng);
      const double h = 2.0 * std::numbers::pi * unit(rng), v = 200.0 + 400.0 * unit(rng);
      collision::MovingDisc& disc = discs[i][static_cast<std::size_t>(j)];
      disc = collision::MovingDisc{
          inputs[i].pose.position() + geometry::Vec2{std::cos(a), std::sin(a)} * d,
          150.0 + 20.0 + 20.0 * unit(rng), geometry::Vec2{std::cos(h), std::sin(h)} * v};
      discs[i][static_cast<std::size_t>(o.robots + j)] =
          disc.turned_round(collision::kTurnedRoundFor_s);  // as nav-run
    }
    inputs[i].disc_check = &disc_check;
    inputs[i].discs = std::span<const collision::MovingDisc>(
        discs[i].data(), 2 * static_cast<std::size_t>(o.robots));
  }
  // gdwa-rhc descends the goal's NF: the bundle's, or one computed here at 10 mm.
  const geometry::Vec2 goal = goal_of(o, bundle);
  map::NavGrid grid;
  const std::string goal_name =
      !o.goal.empty() ? o.goal : (bundle.map.goals.empty() ? "" : bundle.map.goals.front().name);
  if (const map::NavGrid* g = bundle.find_nav_grid(goal_name, o.shape)) {
    grid = *g;
  } else {
    grid = planning::goal_nav_function(bundle, shape.shape, goal);
  }
  const dwa::GridField field(&grid);
  r.counts_note = "per cycle, means over the seeded states (sampling, collision checks, ranking)";
  for (const auto ranking : {dwa::Ranking::dwa, dwa::Ranking::gdwa_rhc}) {
    dwa::ControllerParams params = bench::sampling_params(*kind, o.resolution);
    params.ranking = ranking;
    dwa::Controller controller(world, limits, params);
    for (auto& in : inputs) in.field = ranking == dwa::Ranking::gdwa_rhc ? &field : nullptr;
    const std::string name = std::string("cycle-") + dwa::to_string(ranking);
    r.results.push_back(
        bench::measure(name, measure_options(o, err, {2000, 20, 1, 4.0}), [&](std::int64_t k) {
          bench::do_not_optimize(
              controller.cycle(inputs[static_cast<std::size_t>(k) % inputs.size()]));
        }));
    const bench::CycleCounts c = bench::mean_cycle_counts(controller, inputs);
    const std::string key = dwa::to_string(ranking);
    r.counts.push_back({key + ".samples", c.samples});
    r.counts.push_back({key + ".collision_checks", c.collision_checks});
    r.counts.push_back({key + ".admissible", c.admissible});
    r.counts.push_back(
        {key + ".p99_share_of_cycle", r.results.back().p99_ns / (limits.cycle_s * 1e9)});
  }
  r.counts.push_back({"resolution", o.resolution});
  r.counts.push_back({"robots", static_cast<double>(o.robots)});
  r.counts.push_back({"cycle_ms", limits.cycle_s * 1e3});
  r.counts.push_back({"states", static_cast<double>(inputs.size())});
}

void graph(const BenchOptions& o, const map::Bundle& bundle, Report& r, std::ostream& err) {
  const map::ShapeGeometry& shape = shape_of(bundle, o.shape);
  const auto polygons = planning::circumscribed_polygons(shape);
  r.results.push_back(bench::measure(
      "tangent-graph-build", measure_options(o, err, {200, 3, 1, 3.0}), [&](std::int64_t) {
        bench::do_not_optimize(planning::build_tangent_graph(polygons).node_count());
      }));
  const planning::TangentGraph g = planning::build_tangent_graph(polygons);
  planning::PathPlanner planner(g, shape.radius_mm);
  // Start/goal pairs from seeded free positions across the table.
  const auto points = bench::random_cycle_inputs(bundle, o.shape, 128, o.seed);
  const auto pair = [&](std::int64_t k) {
    const auto i = static_cast<std::size_t>(k) % 64;
    return std::pair{points[2 * i].pose.position(), points[2 * i + 1].pose.position()};
  };
  r.results.push_back(bench::measure("path-query", measure_options(o, err, {2000, 20, 1, 3.0}),
                                     [&](std::int64_t k) {
                                       const auto [s, t] = pair(k);
                                       bench::do_not_optimize(planner.plan(s, t).length_mm);
                                     }));
  // The opponent moves every cycle: inserting it is part of each query.
  const double w = bundle.map.table.width_mm, h = bundle.map.table.height_mm;
  const geometry::Vec2 opponent_at[] = {
      {0.5 * w, 0.25 * h}, {0.37 * w, 0.35 * h}, {0.67 * w, 0.7 * h}, {0.23 * w, 0.6 * h}};
  r.results.push_back(bench::measure(
      "path-query-opponent", measure_options(o, err, {2000, 20, 1, 3.0}), [&](std::int64_t k) {
        const planning::MovingObstacle opponent{opponent_at[k % 4], 150.0, {}};
        planner.set_moving_obstacles({&opponent, 1});
        const auto [s, t] = pair(k);
        bench::do_not_optimize(planner.plan(s, t).length_mm);
      }));
  planner.clear_moving_obstacles();
  int found = 0;
  for (int k = 0; k < 64; ++k) {
    const auto [s, t] = pair(k);
    found += static_cast<bool>(planner.plan(s, t));
  }
  r.counts_note = "queries between 64 seeded pairs of free positions; opponent: 150 mm disc";
  r.counts = {{"polygons", static_cast<double>(polygons.size())},
              {"nodes", g.node_count()},
              {"edges", static_cast<double>(g.edges.size())},
              {"query_pairs", 64},
              {"pairs_with_a_path", found}};
}

void nf(const BenchOptions& o, const map::Bundle& bundle, Report& r, std::ostream& err) {
  if (!(o.resolution_mm > 0) || !std::isfinite(o.resolution_mm)) {
    throw Error("--resolution-mm: expected a positive number of mm");
  }
  const map::ShapeGeometry& shape = shape_of(bundle, o.shape);
  const geometry::Vec2 goal = goal_of(o, bundle);
  const auto pieces = planning::obstacle_pieces(bundle);
  const double tw = bundle.map.table.width_mm, th = bundle.map.table.height_mm;
  r.results.push_back(
      bench::measure("free-mask", measure_options(o, err, {50, 2, 1, 3.0}), [&](std::int64_t) {
        bench::do_not_optimize(
            planning::make_free_mask(tw, th, pieces, shape.radius_mm, o.resolution_mm).free.data());
      }));
  const auto mask = planning::make_free_mask(tw, th, pieces, shape.radius_mm, o.resolution_mm);
  const planning::TangentGraph graph = planning::load_tangent_graph(bundle, shape.shape);
  const std::vector<planning::KnownDistance> known = planning::graph_seeds(graph, goal);
  planning::NavFunctionOptions options;
  options.known = known;
  r.results.push_back(
      bench::measure("fast-marching", measure_options(o, err, {50, 2, 1, 4.0}), [&](std::int64_t) {
        bench::do_not_optimize(planning::compute_nav_function(mask, goal, options).values.data());
      }));
  // The same march without the tangent-graph nodes as secondary sources: what seeding them costs.
  const planning::NavFunctionOptions plain;
  r.results.push_back(bench::measure(
      "fast-marching-no-sources", measure_options(o, err, {50, 2, 1, 4.0}), [&](std::int64_t) {
        bench::do_not_optimize(planning::compute_nav_function(mask, goal, plain).values.data());
      }));
  r.results.push_back(
      bench::measure("dijkstra-8", measure_options(o, err, {50, 2, 1, 4.0}), [&](std::int64_t) {
        bench::do_not_optimize(bench::dijkstra8_nav_function(mask, goal).data());
      }));
  r.add_ratio("fast-marching", "dijkstra-8");
  r.add_ratio("fast-marching-no-sources", "dijkstra-8");
  // Accuracy beside speed: how much longer the 8-connected distances are than the FMM's.
  const map::NavGrid fmm = planning::compute_nav_function(mask, goal, options);
  const std::vector<float> d8 = bench::dijkstra8_nav_function(mask, goal);
  double sum = 0, worst = 0, free_cells = 0, reached = 0;
  for (std::size_t i = 0; i < d8.size(); ++i) {
    free_cells += mask.free[i];
    if (!std::isfinite(fmm.values[i]) || !std::isfinite(d8[i])) continue;
    ++reached;
    if (fmm.values[i] < 10 * o.resolution_mm) continue;  // near the goal both are exact-ish
    const double excess = 100.0 * (d8[i] - fmm.values[i]) / fmm.values[i];
    sum += excess;
    worst = std::max(worst, excess);
  }
  const double cells = static_cast<double>(mask.free.size());
  const auto* f = r.find("fast-marching");
  r.counts_note = "one call computes the goal's NF over the whole table";
  r.counts = {{"resolution_mm", o.resolution_mm},
              {"cells", cells},
              {"free_cells", free_cells},
              {"reached_cells", reached},
              {"secondary_sources", static_cast<double>(known.size())},
              {"fast_marching_ns_per_cell", f->median_ns / cells},
              {"dijkstra8_mean_excess_pct", reached > 0 ? sum / reached : 0.0},
              {"dijkstra8_max_excess_pct", worst}};
}

#if NAV_OFFLINE_TOOLS
void decompose(const BenchOptions& o, const map::Bundle& bundle, Report& r, std::ostream& err) {
  std::vector<const geometry::Polygon*> polygons;
  double vertices = 0, concave = 0;
  for (const map::ObstacleGeometry& ob : bundle.obstacles) {
    if (ob.border) continue;
    polygons.push_back(&ob.polygon);
    vertices += static_cast<double>(ob.polygon.size());
    concave += ob.pieces.size() > 1;
  }
  if (polygons.empty()) throw Error("'" + o.input + "': the map has no obstacles to decompose");
  using M = geometry::DecompositionMethod;
  r.counts_note = "one call decomposes every obstacle of the map";
  r.counts = {{"polygons", static_cast<double>(polygons.size())},
              {"vertices", vertices},
              {"concave_polygons", concave}};
  for (const M method : {M::keil_snoeyink, M::cgal_optimal, M::hertel_mehlhorn}) {
    const std::string name = geometry::to_string(method);
    r.results.push_back(
        bench::measure(name, measure_options(o, err, {500, 5, 1, 3.0}), [&](std::int64_t) {
          for (const geometry::Polygon* p : polygons) {
            bench::do_not_optimize(geometry::decompose_convex(*p, method).size());
          }
        }));
    double pieces = 0, invalid = 0;
    for (const geometry::Polygon* p : polygons) {
      const auto parts = geometry::decompose_convex(*p, method);
      pieces += static_cast<double>(parts.size());
      invalid += !geometry::check_convex_partition(*p, parts).valid;
    }
    r.counts.push_back({name + ".pieces", pieces});
    r.counts.push_back({name + ".invalid_partitions", invalid});
  }
  r.add_ratio("keil-snoeyink", "cgal-optimal");
  r.add_ratio("keil-snoeyink", "hertel-mehlhorn");
}
#endif

void check_common(const BenchOptions& o) {
  if (o.iterations < 0) {
    throw Error("--iterations " + std::to_string(o.iterations) +
                ": expected >= 1 (or 0: defaults)");
  }
  if (o.resolution < 2 || o.resolution > 200) {
    throw Error("--resolution " + std::to_string(o.resolution) + ": expected 2 ... 200");
  }
  if (!dwa::parse_sampler_kind(o.sampling)) {
    throw Error("--sampling '" + o.sampling +
                "': expected grid, radial, stochastic-grid or stochastic-radial");
  }
}

void emit(const std::string& text, const std::string& output, std::ostream& out) {
  if (output.empty()) {
    out << text;
  } else {
    write_file_atomic(output, text);
    out << "wrote " << output << "\n";
  }
}

}  // namespace bench_detail

int run_bench(const BenchOptions& options, std::ostream& out, std::ostream& err) {
  using namespace bench_detail;
  return guarded("nav-bench", err, [&] {
    check_common(options);
    using Fn = void (*)(const BenchOptions&, const map::Bundle&, Report&, std::ostream&);
    const std::pair<const char*, Fn> table[] = {
      {"collision", collision},
      {"samplers", samplers},
      {"cycle", cycle},
      {"graph", graph},
      {"nf", nf},
#if NAV_OFFLINE_TOOLS
      {"decompose", decompose},
#endif
    };
    Fn fn = nullptr;
    for (const auto& [name, f] : table) {
      if (options.benchmark == name) fn = f;
    }
    if (fn == nullptr) {
      throw Error("unknown benchmark '" + options.benchmark +
                  "': expected collision, samplers, cycle, graph, nf, decompose or scaling");
    }
    const map::Bundle bundle = bench::load_bundle_or_map(options.input);
    Report r;
    r.benchmark = options.benchmark;
    r.input = options.input;
    r.shape = options.benchmark == "decompose" ? "" : options.shape;
    if (options.benchmark != "decompose") shape_of(bundle, options.shape);
    r.machine = bench::current_machine();
    fn(options, bundle, r, err);
    emit(options.json ? to_json(r) : to_text(r), options.output, out);
    return ExitCode::ok;
  });
}

}  // namespace nav::cli
