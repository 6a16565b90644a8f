// nav-soak: seeded closed-loop runs on the bundled maps and on random tables, noise and latency
// on, the match's sensors on (simulated localisation and detector, --no-sensing: off), one or two
// opponents on half of them (one in three never gives way), nav-run's default parameters,
// through the same loop nav-run --bus sim drives
// (nav::run::run_simulated). Each run's true poses are checked for contact independently of the
// controller (tests/support/true_contact.hpp). Prints every run that did not reach its goal with
// why, and a summary; exit 0 when there was no contact, every miss is explained and at least
// --min-reached-pct of the goals with a path were reached.
//
//   nav-soak --runs 1000 --seed 1            (scripts/soak.sh)
//   nav-soak --runs 1000 --seed 1 --only 417 --log-dir /tmp/soak   (one run again, with its log)

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <optional>
#include <random>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "nav/core/error.hpp"
#include "nav/geometry/box.hpp"
#include "nav/map/build.hpp"
#include "nav/map/load.hpp"
#include "nav/planning/artefacts.hpp"
#include "nav/planning/path_planner.hpp"
#include "nav/run/simulated.hpp"
#include "nav/trajectory/log.hpp"
#include "random_polygons.hpp"
#include "soak_worlds.hpp"
#include "test_support.hpp"
#include "true_contact.hpp"

namespace {

namespace fs = std::filesystem;
using nav::geometry::Polygon;
using nav::geometry::Pose;
using nav::geometry::Vec2;
using Rng = std::mt19937_64;
using nav::soak::clearance_mm;
using nav::soak::free_point;
using nav::soak::load_worlds;
using nav::soak::mix;
using nav::soak::World;
constexpr double kPi = std::numbers::pi;
// Closing on the other robot at most this fast (mm/s): standing, as far as who ran into whom.
constexpr double kStandingClosing_mm_s = 20.0;

struct Options {
  int runs = 1000;
  std::uint64_t seed = 1;
  int only = -1;  ///< run only this index (same draws as in the full soak)
  std::string log_dir;
  std::string maps_dir = "maps";
  double time_limit_s = 40.0;
  double min_reached_pct = 99.0;
  int tables = 0;  ///< random tables in the pool (0: one per 10 runs, at least 2)
  bool verbose = false;
  bool rude_opponents = false;  ///< opponents that never give way (to measure why they must)
  /// The opponents' acceleration (mm/s², --opponent-accel): > 0, they brake to a stop at each
  /// waypoint and start again, like a robot; 0, they keep their speed and turn round at once
  /// (docs/testing.md has both soaks' figures).
  double opponent_accel_mm_s2 = 0.0;
  /// The controller's base safety margin: nav-run's default. Without sensing (--no-sensing) the
  /// soak's paths run up to 4.5 m, where the dead-reckoning error reaches 35-45 mm; it was
  /// contact-free there only at 40 mm (docs/testing.md).
  double margin_mm = nav::run::RunParams{}.safety_margin_mm;
  /// The match's sensors (tests/scenarios/params/sensing.yaml): localisation fused with
  /// odometry, opponents seen through the simulated detector. Off: dead reckoning, opponents
  /// seen as they are (the soak before docs/sensing.md).
  bool sensing = true;
  int max_disc_checks = -1;  ///< controller.max_disc_checks (< 0: nav-run's default)
};

struct Run {
  int index = 0;
  std::uint64_t seed = 0;
  const World* world = nullptr;
  Pose start, goal;
  nav::dwa::Ranking ranking = nav::dwa::Ranking::dwa;
  nav::dwa::SamplerKind sampler = nav::dwa::SamplerKind::grid;
  std::vector<nav::run::OpponentScript> opponents;  ///< 0-2
  bool path_exists = false;
  double shortest_mm = 0.0;
  bool route_cuts_every_path = false;  ///< the opponent's route crosses every way (below)
};

struct Outcome {
  nav::run::RunReport report;
  nav::test::ContactSummary contacts;
  double final_error_mm = NAN;
  std::string explanation;  ///< why the goal was not reached ("" when reached)
  bool explained = true;
  /// Share of the cycles the robot waited because the planner found no path past the opponent.
  double waiting_share = 0.0;
  /// Share of the cycles it fled a tracked robot (the escape manoeuvre, `evading`).
  double evading_share = 0.0;
  bool blocked_by_opponent = false;
  double drift_mm = 0.0;  ///< largest distance between the estimated and the true position
};

nav::run::RunParams soak_params(const Run& r, const Options& o) {
  nav::run::RunParams p;
  // Noise and latency as tests/scenarios/params/noisy.yaml: 40 ms command latency the controller
  // knows, 0.05 mm encoder ticks, 0.5 % wheel slip.
  p.sim_latency_s = 0.04;
  p.latency_compensation_s = 0.04;
  p.sim_ticks_per_mm = 20.0;
  p.sim_slip_stddev = 0.005;
  p.seed = r.seed;
  p.controller.ranking = r.ranking;
  p.controller.sampler.kind = r.sampler;
  p.controller.sampler.seed = r.seed;
  p.time_limit_s = o.time_limit_s;
  p.safety_margin_mm = o.margin_mm;
  p.max_safety_margin_mm = std::max(p.max_safety_margin_mm, o.margin_mm);
  if (o.max_disc_checks >= 0) p.controller.max_disc_checks = o.max_disc_checks;
  if (o.sensing) {  // as tests/scenarios/params/sensing.yaml
    p.sim_sensors.localisation_enabled = true;
    p.sim_sensors.localisation = nav::sensing::LocalisationSimParams{};  // 10 Hz, 5 mm, 50 ms
    p.sim_sensors.detector_enabled = true;
    p.sim_sensors.detector = nav::sensing::DetectorSimParams{};  // 10 Hz, 15 mm, 80 ms, 10 %
  }
  return p;
}

Outcome execute(const Run& r, const Options& o) {
  nav::run::RunSetup setup;
  setup.bundle = &r.world->bundle;
  nav::run::Leg leg;
  leg.goal = r.goal;
  setup.mission.legs.push_back(leg);
  setup.start = r.start;
  setup.params = soak_params(r, o);
  setup.opponents = r.opponents;
  std::stringstream log;
  setup.log = &log;
  Outcome out;
  out.report = nav::run::run_simulated(setup);
  if (!o.log_dir.empty()) {
    fs::create_directories(o.log_dir);
    std::ofstream(fs::path(o.log_dir) / ("run-" + std::to_string(r.index) + ".csv")) << log.str();
    std::ofstream(fs::path(o.log_dir) / ("run-" + std::to_string(r.index) + ".map.yaml"))
        << r.world->yaml;
  }
  log.seekg(0);
  out.contacts = nav::test::check_log_contacts(r.world->bundle.map, log);
  // Where the robot truly ended: the last logged pose; how long it waited for a path, and fled.
  const nav::trajectory::Trajectory rows = nav::trajectory::parse_csv(log.str(), "run.csv");
  int waiting = 0, evading = 0;
  for (const nav::trajectory::Row& row : rows.rows) {
    waiting += row.status == "waiting-for-path";
    evading += row.status == "evading";
    // Dead-reckoning error while the pose integrates: estimate against the truth (after a stop
    // the estimate freezes while the robot brakes).
    if (row.est && row.status != "stopped" && row.status != "shutting_down" &&
        row.status != "done") {
      out.drift_mm =
          std::max(out.drift_mm, nav::geometry::distance(row.est->position(), row.pose.position()));
    }
  }
  out.waiting_share = double(waiting) / static_cast<double>(rows.rows.size());
  out.evading_share = double(evading) / static_cast<double>(rows.rows.size());
  out.final_error_mm = nav::geometry::distance(rows.rows.back().pose.position(), r.goal.position());

  using nav::run::RunOutcome;
  const RunOutcome got = out.report.outcome;
  if (got == RunOutcome::reached) {
    out.explained = r.path_exists;  // reached a goal the planner said had no path: a planner bug
    if (!r.path_exists) out.explanation = "reached, but the tangent graph said no path";
  } else if (!r.path_exists) {
    out.explanation = "no path (tangent graph, before the run)";
    out.explained = got == RunOutcome::no_path || got == RunOutcome::timed_out;
  } else if (got == RunOutcome::timed_out) {
    char b[160];
    if (!r.opponents.empty() && out.waiting_share >= 0.5 && r.route_cuts_every_path) {
      // The planner found no way past the opponent for most of the run, and the opponent's
      // route crosses every way: it patrols across the only passage. No path existed most of
      // the time.
      out.blocked_by_opponent = true;
      std::snprintf(b, sizeof b, "time limit: the opponents blocked every path %.0f %% of the time",
                    100.0 * out.waiting_share);
    } else {
      std::snprintf(b, sizeof b,
                    "time limit%s (waited for a path %.0f %% of the time, fled a tracked robot "
                    "%.0f %%)",
                    r.opponents.empty() ? "" : ", opponents on the table",
                    100.0 * out.waiting_share, 100.0 * out.evading_share);
    }
    out.explanation = b;
  } else if (got == RunOutcome::no_path && !r.opponents.empty()) {
    out.explanation = "no path at the time (opponent)";
  } else {
    out.explanation = std::string("UNEXPLAINED ") + nav::run::to_string(got);
    out.explained = false;
  }
  if (out.contacts.contacts > 0 || got == RunOutcome::collision) out.explained = false;
  return out;
}

std::string pose_text(const Pose& p) {
  char b[64];
  std::snprintf(b, sizeof b, "%.0f,%.0f,%.0f", p.x_mm, p.y_mm, p.theta_rad * 180.0 / kPi);
  return b;
}

int usage(const char* why) {
  std::fprintf(
      stderr,
      "nav-soak: %s\nusage: nav-soak [--runs N] [--seed S] [--only I] [--log-dir DIR]\n"
      "  [--maps DIR] [--time-limit-s T] [--min-reached-pct P] [--tables K] "
      "[--verbose]\n  [--rude-opponents] [--opponent-accel A] [--margin-mm M] [--no-sensing]\n"
      "  [--max-disc-checks N]\n",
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
    } else if (a == "--time-limit-s") {
      o.time_limit_s = std::atof(value());
    } else if (a == "--min-reached-pct") {
      o.min_reached_pct = std::atof(value());
    } else if (a == "--tables") {
      o.tables = std::atoi(value());
    } else if (a == "--margin-mm") {
      o.margin_mm = std::atof(value());
    } else if (a == "--max-disc-checks") {
      o.max_disc_checks = std::atoi(value());
    } else if (a == "--no-sensing") {
      o.sensing = false;
    } else if (a == "--rude-opponents") {
      o.rude_opponents = true;
    } else if (a == "--opponent-accel") {
      o.opponent_accel_mm_s2 = std::atof(value());
    } else if (a == "--verbose") {
      o.verbose = true;
    } else {
      return usage(("unknown argument " + a).c_str());
    }
  }
  if (o.runs <= 0 || o.time_limit_s <= 0) return usage("--runs and --time-limit-s must be > 0");
  const auto wall_start = std::chrono::steady_clock::now();

  // The worlds: every bundled map, and a pool of random tables.
  std::vector<std::unique_ptr<World>> bundled, random_tables;
  try {
    load_worlds(o.maps_dir, o.tables > 0 ? o.tables : std::max(2, o.runs / 10), o.seed, bundled,
                random_tables);
  } catch (const nav::Error& e) {
    std::fprintf(stderr, "nav-soak: error: %s\n", e.what());
    return 2;
  }
  if (bundled.empty()) return usage(("no maps in " + o.maps_dir).c_str());
  const double setup_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  std::printf(
      "nav-soak: %d runs, seed %llu, %zu bundled maps, %zu random tables (built in %.1f s)\n",
      o.runs, static_cast<unsigned long long>(o.seed), bundled.size(), random_tables.size(),
      setup_s);

  int done = 0, with_path = 0, reached = 0, no_path = 0, timeouts = 0, contact_runs = 0;
  int contact_poses = 0, unexplained = 0, opponent_runs = 0, other_misses = 0, blocked = 0;
  int route_cuts = 0, route_cuts_reached = 0;  // opponent runs whose route crosses every way
  int two_opponent_runs = 0, rude_opponents = 0;
  int run_into = 0;  // contact runs where the opponent ran into a robot backing away or standing
  double timeout_waiting = 0.0, timeout_evading = 0.0;  // summed shares over the timed-out runs
  std::vector<double> final_errors;  // true final position error of the reached runs
  double slowest_ms = 0.0, sim_s = 0.0, worst_final_mm = -1.0;
  int slowest_run = -1, worst_final_run = -1;
  long long cycles = 0;
  std::vector<double> drifts;
  constexpr nav::dwa::SamplerKind kSamplers[] = {
      nav::dwa::SamplerKind::grid, nav::dwa::SamplerKind::radial,
      nav::dwa::SamplerKind::stochastic_grid, nav::dwa::SamplerKind::stochastic_radial};

  for (int i = 0; i < o.runs; ++i) {
    if (o.only >= 0 && i != o.only) continue;
    Run r;
    r.index = i;
    r.seed = mix(o.seed * 1000003ULL + static_cast<std::uint64_t>(i));
    Rng rng(r.seed);
    // An opponent on every other run, half of each on the bundled maps and half on random
    // tables; the map, the ranking and the sampler drawn independently of those.
    const bool with_opponent = (i % 2) == 1;
    const bool on_random = ((i / 2) % 2) == 1;
    const auto pick = [&](std::size_t n) {
      return static_cast<std::size_t>(nav::test::uniform_int(rng, 0, static_cast<int>(n) - 1));
    };
    r.world = on_random ? random_tables[pick(random_tables.size())].get()
                        : bundled[pick(bundled.size())].get();
    r.ranking = pick(2) == 0 ? nav::dwa::Ranking::dwa : nav::dwa::Ranking::gdwa_rhc;
    r.sampler = kSamplers[pick(4)];
    // Start and goal where the robot can turn on the spot: the circumcircle of the controller's
    // outline (grown by the margin, up to sqrt(2) x at a square corner) and 20 mm to spare.
    const double clearance = r.world->radius_mm + 1.5 * o.margin_mm + 20.0;
    const std::optional<Vec2> s = free_point(rng, *r.world, clearance);
    Vec2 goal_at{0.0, 0.0};
    bool found = false;
    for (int attempt = 0; attempt < 50 && s && !found; ++attempt) {
      const std::optional<Vec2> g = free_point(rng, *r.world, clearance);
      found = g && nav::geometry::distance(*s, *g) >= 400.0;
      if (found) goal_at = *g;
    }
    if (!s || !found) {
      std::printf("run %d (%s): no free start/goal pair found; skipped\n", i,
                  r.world->name.c_str());
      continue;
    }
    r.start = {s->x, s->y, nav::test::uniform(rng, -kPi, kPi)};
    r.goal = {goal_at.x, goal_at.y, nav::test::uniform(rng, -kPi, kPi)};
    if (with_opponent) {
      // One or two opponents; with sensing on, one in three never gives way (the controller
      // predicts their motion and must keep out of their way).
      const int count = o.sensing ? nav::test::uniform_int(rng, 1, 2) : 1;
      for (int k = 0; k < count; ++k) {
        std::optional<nav::run::OpponentScript> opp = nav::soak::random_opponent(
            rng, *r.world, r.start.position(), r.goal.position(), o.opponent_accel_mm_s2);
        if (!opp) continue;
        const bool rude = o.rude_opponents || (o.sensing && nav::test::uniform_int(rng, 0, 2) == 0);
        if (rude) opp->give_way_mm = 0.0;
        r.opponents.push_back(*opp);
      }
    }
    {
      nav::planning::PathPlanner planner(*r.world->graph, r.world->radius_mm);
      const nav::planning::PathResult path = planner.plan(r.start.position(), r.goal.position());
      r.path_exists = static_cast<bool>(path);
      r.shortest_mm = path.length_mm;
    }

    Outcome out;
    try {
      r.route_cuts_every_path = r.path_exists && !r.opponents.empty() &&
                                nav::soak::route_cuts_every_path(
                                    *r.world, r.opponents, r.start.position(), r.goal.position());
      out = execute(r, o);
    } catch (const nav::Error& e) {
      out.explanation = std::string("UNEXPLAINED set-up error: ") + e.what();
      out.explained = false;
    }
    ++done;
    opponent_runs += r.opponents.empty() ? 0 : 1;
    two_opponent_runs += r.opponents.size() > 1 ? 1 : 0;
    for (const nav::run::OpponentScript& opp : r.opponents) rude_opponents += opp.give_way_mm == 0;
    const bool ok = out.report.outcome == nav::run::RunOutcome::reached;
    blocked += out.blocked_by_opponent;
    route_cuts += r.route_cuts_every_path;
    route_cuts_reached += r.route_cuts_every_path && ok;
    with_path += r.path_exists && !out.blocked_by_opponent;
    reached += r.path_exists && ok;
    no_path += !r.path_exists;
    const bool timed_out = r.path_exists && !out.blocked_by_opponent &&
                           out.report.outcome == nav::run::RunOutcome::timed_out;
    timeouts += timed_out;
    if (timed_out) {
      timeout_waiting += out.waiting_share;
      timeout_evading += out.evading_share;
    }
    other_misses += r.path_exists && !ok && out.report.outcome != nav::run::RunOutcome::timed_out;
    contact_runs += out.contacts.contacts > 0;
    // Run into: the robot backing away from the opponent or standing (closing at most
    // kStandingClosing_mm_s) while the opponent came at it.
    run_into += out.contacts.contacts > 0 &&
                out.contacts.robot_closing_mm_s <= kStandingClosing_mm_s &&
                out.contacts.opponent_closing_mm_s > kStandingClosing_mm_s;
    contact_poses += out.contacts.contacts;
    unexplained += !out.explained;
    cycles += out.report.cycles;
    drifts.push_back(out.drift_mm);
    if (ok) {
      final_errors.push_back(out.final_error_mm);
      if (out.final_error_mm > worst_final_mm) {
        worst_final_mm = out.final_error_mm;
        worst_final_run = i;
      }
    }
    sim_s += out.report.time_s;
    if (out.report.worst_cycle_ms > slowest_ms) {
      slowest_ms = out.report.worst_cycle_ms;
      slowest_run = i;
    }
    if (!ok || out.contacts.contacts > 0 || !out.explained || o.verbose) {
      std::printf(
          "run %d (%s, %s/%s%s): start %s goal %s: %s: %s | shortest %.0f mm | %.1f s | %.0f mm "
          "from the goal | drift %.0f mm | %s",
          i, r.world->name.c_str(), nav::dwa::to_string(r.ranking), nav::dwa::to_string(r.sampler),
          r.opponents.empty() ? "" : (r.opponents.size() > 1 ? ", 2 opponents" : ", opponent"),
          pose_text(r.start).c_str(), pose_text(r.goal).c_str(),
          nav::run::to_string(out.report.outcome), out.report.message.c_str(), r.shortest_mm,
          out.report.time_s, out.final_error_mm, out.drift_mm,
          out.explanation.empty() ? "ok" : out.explanation.c_str());
      if (out.contacts.contacts > 0) {
        std::printf(" | CONTACT with %s at t %.2f s, pose %s (%d poses)",
                    out.contacts.first_what.c_str(), out.contacts.first_t_s,
                    pose_text(out.contacts.first_pose).c_str(), out.contacts.contacts);
        if (std::isfinite(out.contacts.robot_closing_mm_s)) {
          std::printf(" | closing: the robot %.0f mm/s, the opponent %.0f mm/s",
                      out.contacts.robot_closing_mm_s, out.contacts.opponent_closing_mm_s);
        }
      }
      std::printf("\n");
    }
    std::fflush(stdout);
  }

  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const double pct = with_path > 0 ? 100.0 * reached / with_path : 100.0;
  std::printf(
      "summary: %d runs (%d with opponents, %d with two; %d opponents never give way) | %d with "
      "a path, %d reached (%.2f %%) | %d no path | %d blocked by an opponent | %d timed out | "
      "%d other misses | contacts %d (%d runs) | unexplained %d | slowest cycle %.2f ms (run "
      "%d) | %lld cycles, %.0f s simulated, %.0f s wall | sensing %s, margin %.0f mm | "
      "opponents' acceleration %s\n",
      done, opponent_runs, two_opponent_runs, rude_opponents, with_path, reached, pct, no_path,
      blocked, timeouts, other_misses, contact_poses, contact_runs, unexplained, slowest_ms,
      slowest_run, cycles, sim_s, wall_s, o.sensing ? "on" : "off", o.margin_mm,
      o.opponent_accel_mm_s2 > 0.0
          ? (std::to_string(static_cast<int>(o.opponent_accel_mm_s2)) + " mm/s^2").c_str()
          : "unbounded (they turn round at once)");
  std::printf(
      "opponent routes crossing every way from start to goal: %d runs, %d of them reached (the "
      "robot got through while the way was free)\n",
      route_cuts, route_cuts_reached);
  if (timeouts > 0) {
    std::printf(
        "the timed-out runs spent %.0f %% of their cycles waiting for a path and %.0f %% fleeing "
        "a tracked robot\n",
        100.0 * timeout_waiting / timeouts, 100.0 * timeout_evading / timeouts);
  }
  if (contact_runs > 0) {
    std::printf(
        "contacts with an opponent coming at a robot that backed away from it or stood: %d of "
        "the %d runs with contact\n",
        run_into, contact_runs);
  }
  if (!drifts.empty()) {
    std::sort(drifts.begin(), drifts.end());
    std::printf(
        "%s: largest estimate error per run: median %.1f mm, 99th percentile %.1f mm, max "
        "%.1f mm (base safety margin %.0f mm)\n",
        o.sensing ? "localisation" : "dead reckoning", drifts[drifts.size() / 2],
        drifts[drifts.size() * 99 / 100], drifts.back(), o.margin_mm);
  }
  if (!final_errors.empty()) {
    std::sort(final_errors.begin(), final_errors.end());
    std::printf(
        "true final position error of the reached goals: median %.1f mm, max %.1f mm (run %d)\n",
        final_errors[final_errors.size() / 2], final_errors.back(), worst_final_run);
  }
  const bool pass = contact_runs == 0 && unexplained == 0 && pct >= o.min_reached_pct;
  std::printf("%s\n", pass ? "PASS" : "FAIL");
  return pass ? 0 : 1;
}
