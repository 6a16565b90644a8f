// nav-dock-soak: seeded closed-loop runs to goal poses close to obstacles (docs/docking.md,
// docs/testing.md). Each goal is a random pose whose exact outline fits with 5-80 mm to the
// nearest obstacle or table edge, on the bundled maps and on random tables; the robot starts at
// a random free pose (runs where the tangent graph finds no path from it to the goal are not
// counted). A run counts as reached when nav-run reports it reached and the true final pose is
// within --within-mm and --within-deg of the goal: with the ideal robot 5 mm and 1°, nav-run's
// goal tolerance set to those; with --noisy (tests/scenarios/params/noisy.yaml) nav-run's
// default tolerance, 20 mm and 3°. --opponents puts an opponent that gives way (nav-soak's,
// never near the start or the goal) on every other run, seen through the detector with
// --sensing; a run it blocks as in nav-soak (its route cuts every way and the robot waited for
// a path most of the time) is not counted. Every logged true pose is checked for contact (the
// opponent's true disc too). Exit 0 when at least --min-reached-pct are reached, no run touches and
// every miss is explained; 1 otherwise; 2 on bad arguments.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "nav/collision/free_distance.hpp"
#include "nav/collision/world.hpp"
#include "nav/core/error.hpp"
#include "nav/geometry/distance.hpp"
#include "nav/geometry/kinematics.hpp"
#include "nav/planning/path_planner.hpp"
#include "nav/run/simulated.hpp"
#include "nav/trajectory/log.hpp"
#include "soak_worlds.hpp"
#include "test_support.hpp"
#include "true_contact.hpp"

namespace {

namespace fs = std::filesystem;
using nav::geometry::Pose;
using nav::geometry::Vec2;
using nav::soak::Rng;
using nav::soak::World;
constexpr double kPi = std::numbers::pi;

struct Options {
  int runs = 400;
  std::uint64_t seed = 1;
  int only = -1;
  std::string log_dir;
  std::string maps_dir = "maps";
  int tables = 8;
  bool noisy = false;
  bool sensing =
      false;  ///< --sensing: noisy, with localisation (tests/scenarios/params/sensing.yaml)
  /// --opponents: one opponent on every other run, patrolling as in nav-soak and giving way;
  /// --rude-opponents: the same ones never give way.
  bool opponents = false, rude_opponents = false;
  double time_limit_s = 40.0;
  double min_clearance_mm = 5.0, max_clearance_mm = 80.0;
  double within_mm = NAN, within_deg = NAN;  ///< NaN: 5 mm / 1° ideal, the goal tolerance noisy
  double min_reached_pct = NAN;              ///< NaN: 98 ideal, 95 noisy
};

// The exact outline at `pose` against every obstacle (borders included): the least distance
// between their boundaries, or -1 when they touch.
double outline_clearance_mm(const World& w, const nav::collision::CollisionWorld& exact,
                            const Pose& pose) {
  if (nav::collision::footprint_touches(exact, pose)) return -1.0;
  const double c = std::cos(pose.theta_rad), s = std::sin(pose.theta_rad);
  std::vector<Vec2> robot;
  for (const Vec2 v : exact.robot) {
    robot.push_back({pose.x_mm + c * v.x - s * v.y, pose.y_mm + s * v.x + c * v.y});
  }
  double best2 = INFINITY;
  for (const nav::map::ObstacleGeometry& o : w.bundle.obstacles) {
    const auto& poly = o.polygon;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Vec2 a = poly[i], b = poly[(i + 1) % poly.size()];
      for (std::size_t j = 0; j < robot.size(); ++j) {
        best2 = std::min(
            best2, nav::geometry::segment_distance2(a, b, robot[j], robot[(j + 1) % robot.size()]));
      }
    }
  }
  return std::sqrt(best2);
}

struct Run {
  int index = 0;
  std::uint64_t seed = 0;
  const World* world = nullptr;
  Pose start, goal;
  double clearance_mm = 0.0;
  nav::dwa::Ranking ranking = nav::dwa::Ranking::dwa;
};

int usage(const char* why) {
  std::fprintf(stderr,
               "nav-dock-soak: %s\nusage: nav-dock-soak [--runs N] [--seed S] [--only I] "
               "[--log-dir DIR] [--maps DIR]\n  [--tables K] [--noisy] [--sensing] [--opponents] "
               "[--rude-opponents] [--time-limit-s T] "
               "[--within-mm D] [--within-deg A] [--min-reached-pct P]\n",
               why);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> const char* {
      if (i + 1 >= argc) std::exit(usage(("missing value for " + a).c_str()));
      return argv[++i];
    };
    if (a == "--runs") {
      o.runs = std::atoi(value());
    } else if (a == "--seed") {
      o.seed = std::strtoull(value(), nullptr, 10);
    } else if (a == "--only") {
      o.only = std::atoi(value());
    } else if (a == "--log-dir") {
      o.log_dir = value();
    } else if (a == "--maps") {
      o.maps_dir = value();
    } else if (a == "--tables") {
      o.tables = std::atoi(value());
    } else if (a == "--noisy") {
      o.noisy = true;
    } else if (a == "--sensing") {
      o.noisy = o.sensing = true;
    } else if (a == "--opponents") {
      o.opponents = true;
    } else if (a == "--rude-opponents") {
      o.opponents = o.rude_opponents = true;
    } else if (a == "--time-limit-s") {
      o.time_limit_s = std::atof(value());
    } else if (a == "--within-mm") {
      o.within_mm = std::atof(value());
    } else if (a == "--within-deg") {
      o.within_deg = std::atof(value());
    } else if (a == "--min-reached-pct") {
      o.min_reached_pct = std::atof(value());
    } else {
      return usage(("unknown argument " + a).c_str());
    }
  }
  if (o.runs <= 0 || o.tables < 0 || o.time_limit_s <= 0)
    return usage("bad --runs/--tables/--time-limit-s");
  const nav::run::RunParams defaults;
  if (std::isnan(o.within_mm)) o.within_mm = o.noisy ? defaults.goal_tolerance_mm : 5.0;
  if (std::isnan(o.within_deg)) {
    o.within_deg = o.noisy ? defaults.heading_tolerance_rad * 180.0 / kPi : 1.0;
  }
  if (std::isnan(o.min_reached_pct)) o.min_reached_pct = o.noisy ? 95.0 : 98.0;

  std::vector<std::unique_ptr<World>> bundled, random_tables;
  std::vector<nav::collision::CollisionWorld> exact_bundled, exact_random;
  try {
    nav::soak::load_worlds(o.maps_dir, o.tables, o.seed, bundled, random_tables);
    for (const auto& w : bundled)
      exact_bundled.push_back(nav::collision::make_collision_world(w->bundle, "default"));
    for (const auto& w : random_tables)
      exact_random.push_back(nav::collision::make_collision_world(w->bundle, "default"));
  } catch (const nav::Error& e) {
    std::fprintf(stderr, "nav-dock-soak: error: %s\n", e.what());
    return 2;
  }
  if (bundled.empty()) return usage(("no maps in " + o.maps_dir).c_str());
  std::printf(
      "nav-dock-soak: %d runs, seed %llu, %zu bundled maps, %zu random tables, %s robot%s, "
      "goals %.0f-%.0f mm from the nearest obstacle, reached within %.0f mm and %.1f deg\n",
      o.runs, static_cast<unsigned long long>(o.seed), bundled.size(), random_tables.size(),
      o.noisy ? "noisy" : "ideal", o.sensing ? " with localisation" : "", o.min_clearance_mm,
      o.max_clearance_mm, o.within_mm, o.within_deg);
  const auto wall_start = std::chrono::steady_clock::now();

  int done = 0, reached = 0, refused = 0, timed_out = 0, imprecise = 0, contact_runs = 0;
  int unexplained = 0, docked = 0, via = 0, no_path = 0, timed_out_with_opponent = 0;
  int opponent_runs = 0, blocked = 0;
  std::vector<double> errors_mm, errors_deg;
  for (int i = 0; i < o.runs; ++i) {
    if (o.only >= 0 && i != o.only) continue;
    Run r;
    r.index = i;
    r.seed = nav::soak::mix(o.seed * 1000003ULL + static_cast<std::uint64_t>(i));
    Rng rng(r.seed);
    const bool on_random = (i % 2) == 1 && !random_tables.empty();
    const std::size_t k = static_cast<std::size_t>(nav::test::uniform_int(
        rng, 0, static_cast<int>((on_random ? random_tables : bundled).size()) - 1));
    r.world = (on_random ? random_tables : bundled)[k].get();
    const nav::collision::CollisionWorld& exact = (on_random ? exact_random : exact_bundled)[k];
    r.ranking = nav::test::uniform_int(rng, 0, 1) == 0 ? nav::dwa::Ranking::dwa
                                                       : nav::dwa::Ranking::gdwa_rhc;
    // The goal: a pose whose outline fits with 5-80 mm to spare (rejection sampling).
    bool found = false;
    const auto& table = r.world->bundle.map.table;
    for (int attempt = 0; attempt < 20000 && !found; ++attempt) {
      const Pose g{nav::test::uniform(rng, 0, table.width_mm),
                   nav::test::uniform(rng, 0, table.height_mm), nav::test::uniform(rng, -kPi, kPi)};
      const double c = outline_clearance_mm(*r.world, exact, g);
      if (c >= o.min_clearance_mm && c <= o.max_clearance_mm) {
        r.goal = g;
        r.clearance_mm = c;
        found = true;
      }
    }
    const double start_clearance = r.world->radius_mm + 1.5 * defaults.safety_margin_mm + 20.0;
    std::optional<Vec2> s;
    for (int attempt = 0; attempt < 50 && found; ++attempt) {
      s = nav::soak::free_point(rng, *r.world, start_clearance);
      if (s && nav::geometry::distance(*s, r.goal.position()) >= 400.0) break;
      s.reset();
    }
    if (!found || !s) {
      std::printf("run %d (%s): no goal or start found; skipped\n", i, r.world->name.c_str());
      continue;
    }
    r.start = {s->x, s->y, nav::test::uniform(rng, -kPi, kPi)};
    // The opponent from a stream of its own: the same starts and goals with and without.
    std::optional<nav::run::OpponentScript> opponent;
    if (o.opponents && (i / 2) % 2 == 0) {
      Rng orng(nav::soak::mix(r.seed ^ 0x6f70706f6e656e74ULL));
      opponent =
          nav::soak::random_opponent(orng, *r.world, r.start.position(), r.goal.position(), 0.0);
      if (opponent && o.rude_opponents) opponent->give_way_mm = 0.0;
    }
    // Goals no path leads to (a region of a random table walled off from the start) do not
    // count, as in nav-soak.
    {
      nav::planning::PathPlanner planner(*r.world->graph, r.world->radius_mm);
      if (!planner.plan(r.start.position(), r.goal.position())) {
        ++no_path;
        continue;
      }
    }
    ++done;
    opponent_runs += opponent.has_value();

    nav::run::RunSetup setup;
    setup.bundle = &r.world->bundle;
    nav::run::Leg leg;
    leg.goal = r.goal;
    setup.mission.legs.push_back(leg);
    setup.start = r.start;
    setup.params.seed = r.seed;
    setup.params.controller.ranking = r.ranking;
    setup.params.controller.sampler.seed = r.seed;
    setup.params.time_limit_s = o.time_limit_s;
    if (!o.noisy) {  // the precision asked for is the tolerance
      setup.params.goal_tolerance_mm = o.within_mm;
      setup.params.heading_tolerance_rad = o.within_deg * kPi / 180.0;
    } else {  // as tests/scenarios/params/noisy.yaml
      setup.params.sim_latency_s = 0.04;
      setup.params.latency_compensation_s = 0.04;
      setup.params.sim_ticks_per_mm = 20.0;
      setup.params.sim_slip_stddev = 0.005;
    }
    if (o.sensing) {  // the match's localisation: 10 Hz, σ 5 mm, 50 ms late
      setup.params.sim_sensors.localisation_enabled = true;
      setup.params.sim_sensors.localisation = nav::sensing::LocalisationSimParams{};
      if (opponent) {  // and the detector: 10 Hz, 15 mm, 80 ms late, 10 % missed
        setup.params.sim_sensors.detector_enabled = true;
        setup.params.sim_sensors.detector = nav::sensing::DetectorSimParams{};
      }
    }
    std::vector<nav::run::OpponentScript> opponents;
    if (opponent) opponents.push_back(*opponent);
    setup.opponents = opponents;
    std::stringstream log;
    setup.log = &log;
    char head[200];
    std::snprintf(head, sizeof head,
                  "run %d (%s, %s%s): start %.0f,%.0f,%.0f goal %.0f,%.0f,%.0f (%.0f mm clear)", i,
                  r.world->name.c_str(), nav::dwa::to_string(r.ranking),
                  opponent ? ", opponent" : "", r.start.x_mm, r.start.y_mm,
                  r.start.theta_rad * 180 / kPi, r.goal.x_mm, r.goal.y_mm,
                  r.goal.theta_rad * 180 / kPi, r.clearance_mm);
    nav::run::RunReport report;
    try {
      report = nav::run::run_simulated(setup);
    } catch (const nav::Error& e) {
      // Refused before the first cycle: no approach (docs/docking.md). An explained miss.
      ++refused;
      std::printf("%s: refused: %s\n", head, e.what());
      continue;
    }
    if (!o.log_dir.empty()) {
      fs::create_directories(o.log_dir);
      std::ofstream(fs::path(o.log_dir) / ("run-" + std::to_string(i) + ".csv")) << log.str();
      std::ofstream(fs::path(o.log_dir) / ("run-" + std::to_string(i) + ".map.yaml"))
          << r.world->yaml;
    }
    log.seekg(0);
    const nav::test::ContactSummary contacts =
        nav::test::check_log_contacts(r.world->bundle.map, log);
    const nav::trajectory::Trajectory rows = nav::trajectory::parse_csv(log.str(), "run.csv");
    // Docked with a turn on the way in: docking, a turn on the spot, docking again.
    bool was_docking = false;
    int dock_stretches = 0;
    std::string last_status;
    int waiting = 0;
    for (const nav::trajectory::Row& row : rows.rows) {
      waiting += row.status == "waiting-for-path";
      was_docking |= row.status == "docking";
      dock_stretches += row.status == "docking" && last_status == "final-turn";
      last_status = row.status;
    }
    docked += was_docking;
    via += dock_stretches >= 2;
    const Pose end = rows.rows.back().pose;
    const double err_mm = nav::geometry::distance(end.position(), r.goal.position());
    const double err_deg =
        std::abs(nav::geometry::wrap_angle(end.theta_rad - r.goal.theta_rad)) * 180.0 / kPi;
    if (contacts.contacts > 0) {
      ++contact_runs;
      ++unexplained;
      std::printf("%s: CONTACT at t %.2f s with %s (%d poses) | %s\n", head, contacts.first_t_s,
                  contacts.first_what.c_str(), contacts.contacts, report.message.c_str());
      continue;
    }
    if (report.outcome == nav::run::RunOutcome::reached) {
      errors_mm.push_back(err_mm);
      errors_deg.push_back(err_deg);
      if (err_mm <= o.within_mm && err_deg <= o.within_deg) {
        ++reached;
      } else {
        ++imprecise;
        std::printf("%s: reached, but %.1f mm and %.2f deg off (true pose)%s\n", head, err_mm,
                    err_deg, was_docking ? ", docked" : "");
      }
    } else if (report.outcome == nav::run::RunOutcome::timed_out && opponent &&
               2 * waiting >= static_cast<int>(rows.rows.size()) &&
               nav::soak::route_cuts_every_path(*r.world, opponents, r.start.position(),
                                                r.goal.position())) {
      // As in nav-soak: the opponent patrols across every way to the goal and the robot waited
      // for a path most of the time. No path most of the time: not counted.
      ++blocked;
      --done;
      --opponent_runs;
      std::printf("%s: time limit: the opponent blocked every path %.0f %% of the time\n", head,
                  100.0 * waiting / static_cast<double>(rows.rows.size()));
    } else if (report.outcome == nav::run::RunOutcome::timed_out) {
      ++timed_out;
      timed_out_with_opponent += opponent.has_value();
      std::printf("%s: timed out (%s) | %.0f mm from the goal%s\n", head, report.message.c_str(),
                  err_mm, was_docking ? ", docking" : "");
    } else {
      ++unexplained;
      std::printf("%s: UNEXPLAINED %s: %s\n", head, nav::run::to_string(report.outcome),
                  report.message.c_str());
    }
  }
  const auto quantile = [](std::vector<double> v, double q) -> double {
    if (v.empty()) return NAN;
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
  };
  const double pct = done > 0 ? 100.0 * reached / done : 0.0;
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  std::printf(
      "summary: %d runs with a path (%d without and %d blocked by the opponent, not counted; %d "
      "with an opponent%s), %d docked "
      "(%d with a turn on the way in) | %d reached within %.0f "
      "mm and %.1f deg (%.2f %%) | %d refused (no approach) | %d timed out (%d with an "
      "opponent) | %d reached less precisely | contacts in %d runs | unexplained %d | %.0f s "
      "wall\n",
      done, no_path, blocked, opponent_runs, o.rude_opponents ? ", never giving way" : "", docked,
      via, reached, o.within_mm, o.within_deg, pct, refused, timed_out, timed_out_with_opponent,
      imprecise, contact_runs, unexplained, wall_s);
  std::printf(
      "true final error of the reached goals: median %.1f mm / %.2f deg, max %.1f mm / "
      "%.2f deg\n",
      quantile(errors_mm, 0.5), quantile(errors_deg, 0.5), quantile(errors_mm, 1.0),
      quantile(errors_deg, 1.0));
  const bool pass = pct >= o.min_reached_pct && contact_runs == 0 && unexplained == 0;
  std::printf("%s\n", pass ? "PASS" : "FAIL");
  return pass ? 0 : 1;
}
