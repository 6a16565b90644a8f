// The navigation service end to end (docs/service.md): nav-run --serve --bus sim as its own
// process, a strategy client over a Unix socket playing a 100 s match on the symmetric table —
// goals named and by coordinates, docked goals, a shape change while moving, a cancel, a goal
// with no path, invalid commands (rejected, the robot unaffected), a disconnect (the robot
// stops), the match end (zero setpoints from the first cycle at its limit, nothing moves after)
// — then the independent contact check (exact predicates) on the trajectory log. The same
// strategy on side B gives the mirrored trajectory.

#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "nav/core/error.hpp"
#include "nav/map/load.hpp"
#include "nav/service/client.hpp"
#include "nav/trajectory/log.hpp"
#include "process.hpp"
#include "true_contact.hpp"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;
using nlohmann::json;

namespace {

constexpr double kMatchS = 100.0;
constexpr double kSimSpeed = 5.0;  // 100 s of match in about 20 s
const char* kMap = NAV_SOURCE_DIR "/tests/scenarios/maps/symmetric.yaml";

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The strategy's side of the connection: commands with fresh ids, events read as they come.
class Strategy {
 public:
  explicit Strategy(const std::string& socket) { connect(socket); }
  void connect(const std::string& socket) {
    const auto end = Clock::now() + 20s;  // nav-run binds once its set-up is done
    for (;;) {
      try {
        client_ = std::make_unique<nav::service::Client>(nav::service::parse_endpoint(socket));
        break;
      } catch (const nav::Error&) {
        if (Clock::now() > end) throw;
        std::this_thread::sleep_for(50ms);
      }
    }
    hello = next_event(10.0);
  }
  void disconnect() { client_.reset(); }
  std::int64_t send(json command) {
    command["id"] = ++id_;
    client_->send_line(command.dump());
    return id_;
  }
  void send_raw(const std::string& line) { client_->send_line(line); }
  /// The next event: one a nested wait set aside first (outermost waits only), else the
  /// socket's.
  json next_event(double timeout_s) {
    if (depth_ <= 1 && !backlog_.empty()) {
      json e = backlog_.front();
      backlog_.erase(backlog_.begin());
      return e;
    }
    const std::optional<std::string> line = client_->read_line(timeout_s);
    if (!line) return json();
    json e = json::parse(*line);
    if (e.value("event", "") == "progress") last_progress = e;
    if (e.value("event", "") == "match") match_events.push_back(e);
    return e;
  }
  /// The first event about `id` among `kinds` (nothing after 30 s of the match's time).
  /// A wait inside another's progress callback sets the events it skips aside for the outer.
  json wait(std::int64_t id, std::initializer_list<const char*> kinds,
            const std::function<void(const json&)>& on_progress = {}) {
    struct Depth {
      int& d;
      explicit Depth(int& x) : d(++x) {}
      ~Depth() { --d; }
    } depth(depth_);
    const auto end = Clock::now() + std::chrono::duration<double>(60.0 / kSimSpeed + 5.0);
    while (Clock::now() < end) {
      const json e = next_event(1.0);
      if (e.is_null()) continue;
      const bool mine = e.contains("id") && !e["id"].is_null() && e["id"].get<std::int64_t>() == id;
      if (mine && e.value("event", "") == "progress" && on_progress) on_progress(e);
      bool wanted = false;
      for (const char* k : kinds) wanted = wanted || (mine && e["event"] == k);
      if (wanted) return e;
      if (depth_ > 1) backlog_.push_back(e);
    }
    return json();
  }
  json status() { return wait(send({{"cmd", "status"}}), {"status"}); }

  json hello;
  json last_progress;
  std::vector<json> match_events;

 private:
  std::unique_ptr<nav::service::Client> client_;
  std::int64_t id_ = 0;
  int depth_ = 0;
  std::vector<json> backlog_;
};

struct MatchRun {
  int exit_code = -1;
  std::string log_path, output;
  double match_start_t_s = NAN;
  double disconnect_t_s = NAN;
  double last_goal_t_s = NAN;         ///< the goal the match's end stops started then
  std::vector<std::string> failures;  ///< the strategy's own checks that did not hold
  std::vector<json> reached;          ///< the reached events, in order
  std::vector<std::string> ended;     ///< how each goal of the plan ended
};

// The match, side A or B, the same strategy (its coordinates are side A's).
// `extra`: more nav-run arguments (a harsher robot, an opponent). strict: every goal of the plan
// must be reached (else goals that fail are recorded in `ended` and the match goes on).
MatchRun play_match(const std::string& bundle, const std::string& dir, char side,
                    const std::vector<std::string>& extra = {}, bool strict = true) {
  MatchRun run;
  const std::string socket = dir + "/nav.sock";
  run.log_path = dir + "/log.csv";
  const std::string output = dir + "/nav-run.out";
  std::vector<std::string> args{NAV_RUN_BIN,   bundle,
                                "--start",     "400,1000,0",
                                "--serve",     socket,
                                "--match-s",   std::to_string(kMatchS),
                                "--sim-speed", std::to_string(kSimSpeed),
                                "--log",       run.log_path,
                                "--side",      std::string(1, side)};
  args.insert(args.end(), extra.begin(), extra.end());
  const pid_t pid = nav::test::spawn_process(args, output);
  if (pid < 0) {
    run.failures.push_back("cannot start nav-run");
    return run;
  }
  const auto expect = [&](bool ok, const std::string& what) {
    if (!ok) run.failures.push_back(what);
  };
  const auto event_is = [](const json& e, const char* kind) {
    return !e.is_null() && e.value("event", "") == kind;
  };
  try {
    Strategy s(socket);
    expect(s.hello.value("protocol", "") == "tablenav-service/1", "hello: " + s.hello.dump());
    // Before the start: no motion allowed; bad lines rejected.
    json e = s.wait(s.send({{"cmd", "goto"}, {"goal", "corner_a"}}), {"accepted", "rejected"});
    expect(event_is(e, "rejected") && e.value("message", "") == "the match has not started",
           "goto before the start: " + e.dump());
    s.send_raw("this is not json");
    e = s.next_event(5.0);
    expect(event_is(e, "rejected") && e["id"].is_null() && e["reason"] == "bad_command",
           "not JSON: " + e.dump());
    e = s.wait(s.send({{"cmd", "start"}}), {"accepted", "rejected"});
    expect(event_is(e, "accepted"), "start: " + e.dump());
    for (int i = 0; i < 50 && s.match_events.empty(); ++i) s.next_event(0.2);
    if (!s.match_events.empty()) run.match_start_t_s = s.match_events.front()["t_s"];

    const auto go = [&](json goal, json options = json::object()) {
      options["cmd"] = "goto";
      options["goal"] = std::move(goal);
      return s.send(options);
    };
    const auto reach = [&](std::int64_t id, const std::string& what,
                           const std::function<void(const json&)>& on_progress = {}) {
      const json a = s.wait(id, {"accepted", "rejected"});
      if (strict) expect(event_is(a, "accepted"), what + ": " + a.dump());
      if (!event_is(a, "accepted")) {
        run.ended.push_back(what + ": " + a.dump());
        return a;
      }
      const json r = s.wait(id, {"reached", "failed"}, on_progress);
      if (strict) expect(event_is(r, "reached"), what + ": " + r.dump());
      if (event_is(r, "reached")) run.reached.push_back(r);
      run.ended.push_back(what + ": " + (r.is_null() ? std::string("no end") : r.dump()));
      return r;
    };
    // 1: a named goal.
    reach(go("corner_a"), "goal 1 corner_a");
    // 2: by coordinates; the arm opens on the way (the paper's shape switch while moving), and
    // an invalid command meanwhile changes nothing.
    bool switched = false, invalid_sent = false;
    reach(go({1100, 1650}), "goal 2 with a shape change", [&](const json& p) {
      if (!invalid_sent && p["remaining_mm"].get<double>() < 900) {
        invalid_sent = true;
        const json bad = s.wait(s.send({{"cmd", "goto"}, {"goal", "corner_b"}, {"speed", 9}}),
                                {"rejected", "accepted"});
        expect(event_is(bad, "rejected") && bad["reason"] == "bad_command",
               "unknown key: " + bad.dump());
      }
      if (!switched && p["remaining_mm"].get<double>() < 650) {
        switched = true;
        const json a =
            s.wait(s.send({{"cmd", "set_shape"}, {"shape", "arm_open"}}), {"accepted", "rejected"});
        expect(event_is(a, "accepted") && a.value("shape", "") == "arm_open",
               "set_shape while moving: " + a.dump());
      }
    });
    if (strict) expect(switched && invalid_sent, "goal 2 ended before the shape change");
    e = s.status();
    if (strict) expect(e.value("shape", "") == "arm_open", "shape after the switch: " + e.dump());
    e = s.wait(s.send({{"cmd", "set_shape"}, {"shape", "default"}}), {"accepted", "rejected"});
    expect(event_is(e, "accepted"), "set_shape at rest: " + e.dump());
    // 3: a docked goal in front of the depot.
    reach(go("block_a_face"), "goal 3 block_a_face (docked)");
    // A goal with no path: refused at once, the robot stays.
    e = s.wait(go("vault_a"), {"accepted", "rejected"});
    expect(event_is(e, "rejected") && e["reason"] == "no_path", "vault_a: " + e.dump());
    // Cancelled half-way (by position, so that both sides cancel at the same place).
    const std::int64_t cancelled = go({1100, 400});
    bool cancel_sent = false;
    e = s.wait(cancelled, {"reached", "failed"}, [&](const json& p) {
      if (!cancel_sent && p["remaining_mm"].get<double>() < 400) {
        cancel_sent = true;
        s.send({{"cmd", "cancel"}, {"goal_id", cancelled}});
      }
    });
    if (strict) expect(event_is(e, "failed") && e["reason"] == "cancelled", "cancel: " + e.dump());
    // 4, 5: by coordinates with a heading; a docked goal on the axis.
    reach(go({1000, 650, 0}), "goal 4");
    reach(go("centre_front"), "goal 5 centre_front (docked)");
    // The strategy disconnects while driving: the robot stops.
    const std::int64_t lost = go({1100, 1500, 90});
    for (const auto end = Clock::now() + 20s; Clock::now() < end;) {
      e = s.next_event(1.0);
      if (e.is_null() || e.value("id", std::int64_t{-1}) != lost) continue;
      if (e["event"] == "progress" && e["remaining_mm"].get<double>() < 500) {
        run.disconnect_t_s = e["t_s"];
        break;
      }
      if (e["event"] == "reached" || e["event"] == "failed" || e["event"] == "rejected") break;
    }
    if (strict) expect(!std::isnan(run.disconnect_t_s), "the goal ended before the disconnect");
    s.disconnect();
    std::this_thread::sleep_for(std::chrono::duration<double>(2.0 / kSimSpeed));
    s.connect(socket);
    e = s.status();
    expect(e["goal_id"].is_null(), "after the disconnect a goal still runs: " + e.dump());
    // 6: back to the start.
    reach(go("start_a"), "goal 6 start_a");
    // The match runs out during a long goal: stopped within a cycle, and for good.
    for (;;) {
      e = s.status();
      if (e.is_null() || e.value("match_left_s", 0.0) < 3.0) break;
      std::this_thread::sleep_for(std::chrono::duration<double>(0.5 / kSimSpeed));
    }
    const std::int64_t last = go("corner_b");
    e = s.wait(last, {"started", "rejected"});
    if (event_is(e, "started")) {
      run.last_goal_t_s = e["t_s"];
      e = s.wait(last, {"reached", "failed"});
      expect(event_is(e, "failed") && e["reason"] == "match_over", "match end: " + e.dump());
    } else {
      // Only when the plan's goals took the whole match (a harsh robot, an opponent).
      if (strict) expect(false, "the last goal: " + e.dump());
      for (int i = 0; i < 100 && s.status().value("match", "") != "over"; ++i) {
        std::this_thread::sleep_for(std::chrono::duration<double>(0.5 / kSimSpeed));
      }
    }
    run.ended.push_back("last goal: " + e.dump());
    e = s.wait(go("corner_a"), {"accepted", "rejected"});
    expect(event_is(e, "rejected") && e.value("message", "") == "the match time is over",
           "goto after the match: " + e.dump());
    for (int i = 0; i < 10; ++i) s.status();  // a moment of standing still to log
  } catch (const std::exception& ex) {
    run.failures.push_back(std::string("strategy: ") + ex.what());
  }
  ::kill(pid, SIGTERM);
  run.exit_code = nav::test::wait_process(pid, 20s);
  run.output = slurp(output);
  return run;
}

// The distance from p to the polyline through `path`.
double distance_to_path(nav::geometry::Vec2 p, const std::vector<nav::geometry::Vec2>& path) {
  double best = INFINITY;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const nav::geometry::Vec2 a = path[i], b = path[i + 1];
    const nav::geometry::Vec2 d = b - a;
    const double len2 = d.x * d.x + d.y * d.y;
    const double t =
        len2 > 0 ? std::clamp(((p - a).x * d.x + (p - a).y * d.y) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, nav::geometry::distance(p, a + t * d));
  }
  return best;
}

class ServiceEndToEnd : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("tablenav-service-e2e-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    bundle_ = (dir_ / "bundle").string();
    const std::string cmd = std::string(NAV_MAP_BIN) + " build " + kMap + " -o " + bundle_ + " > " +
                            (dir_ / "build.out").string() + " 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp((dir_ / "build.out").string());
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static fs::path dir_;
  static std::string bundle_;
};
fs::path ServiceEndToEnd::dir_;
std::string ServiceEndToEnd::bundle_;

TEST_F(ServiceEndToEnd, AMatchOnBothSidesWithoutContactAndMirrored) {
  const nav::map::Map map = nav::map::load_map_file(kMap);
  std::vector<nav::trajectory::Trajectory> logs;
  std::vector<MatchRun> runs;
  for (const char side : {'A', 'B'}) {
    SCOPED_TRACE(std::string("side ") + side);
    const fs::path dir = dir_ / std::string(1, side);
    fs::create_directories(dir);
    MatchRun run = play_match(bundle_, dir.string(), side);
    for (const std::string& f : run.failures) ADD_FAILURE() << f;
    EXPECT_EQ(run.exit_code, 0) << run.output;
    EXPECT_EQ(run.reached.size(), 6u);
    // The independent contact check, every logged cycle.
    std::ifstream log(run.log_path);
    const nav::test::ContactSummary contacts = nav::test::check_log_contacts(map, log);
    EXPECT_GT(contacts.poses, 3000);
    EXPECT_EQ(contacts.contacts, 0)
        << "first at " << contacts.first_t_s << " s: " << contacts.first_what;
    const nav::trajectory::Trajectory t = nav::trajectory::read_csv(run.log_path);
    ASSERT_FALSE(std::isnan(run.match_start_t_s));
    const double end_t = run.match_start_t_s + kMatchS;
    const double cycle_s = map.robot.cycle_s;
    double first_row_at_end = NAN, last_moving_cmd = NAN, stand_after_disconnect = NAN;
    double speed_before_end = 0;
    for (const nav::trajectory::Row& r : t.rows) {
      const bool zero = r.cmd_left_mm_s.value_or(1) == 0 && r.cmd_right_mm_s.value_or(1) == 0;
      if (r.t_s < run.match_start_t_s) {
        EXPECT_TRUE(zero) << "a setpoint before the match at " << r.t_s;
      }
      if (!zero) last_moving_cmd = r.t_s;
      if (r.t_s < end_t - 1e-9) speed_before_end = 0.5 * std::abs(r.v_left_mm_s + r.v_right_mm_s);
      if (r.t_s >= end_t - 1e-9 && std::isnan(first_row_at_end)) first_row_at_end = r.t_s;
      if (!std::isnan(run.disconnect_t_s) && r.t_s > run.disconnect_t_s &&
          std::isnan(stand_after_disconnect) && std::abs(r.v_left_mm_s) < 1 &&
          std::abs(r.v_right_mm_s) < 1) {
        stand_after_disconnect = r.t_s - run.disconnect_t_s;
      }
    }
    // Zero from the first cycle at or past the limit (the last non-zero setpoint before it).
    ASSERT_FALSE(std::isnan(first_row_at_end));
    EXPECT_LT(last_moving_cmd, end_t) << "moving after the match end";
    EXPECT_LT(first_row_at_end - end_t, cycle_s + 1e-9);
    EXPECT_GT(speed_before_end, 100.0) << "the last goal was not under way at the end";
    // The robot stood still within a second of the disconnect (braking from up to 800 mm/s
    // takes 0.53 s; the service notices within its 10 ms poll, the loop within a cycle, plus
    // the progress event's age).
    EXPECT_LT(stand_after_disconnect, 1.0);
    logs.push_back(t);
    runs.push_back(std::move(run));
  }
  ASSERT_EQ(logs.size(), 2u);
  ASSERT_TRUE(map.symmetry.has_value());
  // Side B's trajectory is side A's mirrored: the true positions of one close to the other's path
  // mirrored, and each reached goal's final pose the same in the strategy's frame.
  // Up to the last goal: the strategy starts it by the clock (3 s before the end, seen in
  // status replies polled 10 times a second of wall time), so how far it gets differs.
  std::vector<nav::geometry::Vec2> a_mirrored, b_path;
  for (const auto& r : logs[0].rows) {
    if (r.t_s < runs[0].last_goal_t_s)
      a_mirrored.push_back(map.symmetry->mirror(r.pose.position()));
  }
  for (const auto& r : logs[1].rows) {
    if (r.t_s < runs[1].last_goal_t_s) b_path.push_back(r.pose.position());
  }
  ASSERT_GT(a_mirrored.size(), 1000u);
  ASSERT_GT(b_path.size(), 1000u);
  // The strategy triggers its shape change, cancel and disconnect on progress events (10 per
  // second of the loop's time), so the two sides act up to one such period apart: up to 80 mm
  // along the way at full speed; elsewhere the paths coincide.
  std::vector<double> off_b, off_a;
  for (const auto& p : b_path) off_b.push_back(distance_to_path(p, a_mirrored));
  for (const auto& p : a_mirrored) off_a.push_back(distance_to_path(p, b_path));
  const auto quantile = [](std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
  };
  std::printf(
      "mirror: B to mirrored A: 95%% within %.1f mm, worst %.1f mm; mirrored A to B: "
      "95%% within %.1f mm, worst %.1f mm\n",
      quantile(off_b, 0.95), quantile(off_b, 1.0), quantile(off_a, 0.95), quantile(off_a, 1.0));
  EXPECT_LT(quantile(off_b, 0.95), 5.0);
  EXPECT_LT(quantile(off_a, 0.95), 5.0);
  EXPECT_LT(quantile(off_b, 1.0), 80.0);
  EXPECT_LT(quantile(off_a, 1.0), 80.0);
  ASSERT_EQ(runs[0].reached.size(), runs[1].reached.size());
  for (std::size_t i = 0; i < runs[0].reached.size(); ++i) {
    // Both in the strategy's frame (side B mirrored back by the service): the same pose.
    const json& pa = runs[0].reached[i]["pose"];
    const json& pb = runs[1].reached[i]["pose"];
    EXPECT_NEAR(pa[0].get<double>(), pb[0].get<double>(), 5.0) << "goal " << i + 1;
    EXPECT_NEAR(pa[1].get<double>(), pb[1].get<double>(), 5.0) << "goal " << i + 1;
  }
}

// Test like the table: the same match with a harsher robot than noisy.yaml (60 ms latency,
// 8 ticks/mm, 1 % slip, localisation and the detector on: tests/scenarios/params/harsh.yaml) and
// an opponent that never gives way crossing the robot's routes all match long. Goals may fail
// (blocked, timed out); the robot must never touch anything or the opponent's true disc, and the
// match's end must stop it.
// Not in ctest: the strategy acts on the wall clock, so the opponent's phase when each goal starts
// differs from run to run, and so does the outcome (docs/testing.md has what it gave). Run it
// with build/dev/tests/test_service_e2e --gtest_also_run_disabled_tests --gtest_filter='*Harsh*'.
TEST_F(ServiceEndToEnd, DISABLED_AHarshRobotAndAnOpponentThatNeverGivesWay) {
  const nav::map::Map map = nav::map::load_map_file(kMap);
  const fs::path dir = dir_ / "harsh";
  fs::create_directories(dir);
  const MatchRun run =
      play_match(bundle_, dir.string(), 'A',
                 {"--params", NAV_SOURCE_DIR "/tests/scenarios/params/harsh.yaml", "--opponent",
                  NAV_SOURCE_DIR "/tests/service/opponent-never-yields.yaml"},
                 /*strict=*/false);
  for (const std::string& f : run.failures) ADD_FAILURE() << f;
  for (const std::string& e : run.ended) std::printf("harsh: %s\n", e.c_str());
  std::printf("harsh: %zu of 6 goals reached\n", run.reached.size());
  EXPECT_EQ(run.exit_code, 0) << run.output;
  std::ifstream log(run.log_path);
  const nav::test::ContactSummary contacts = nav::test::check_log_contacts(map, log);
  EXPECT_GT(contacts.poses, 3000);
  EXPECT_EQ(contacts.contacts, 0) << "first at " << contacts.first_t_s
                                  << " s: " << contacts.first_what;
  EXPECT_GE(run.reached.size(), 4u);
  const double end_t = run.match_start_t_s + kMatchS;
  for (const nav::trajectory::Row& r : nav::trajectory::read_csv(run.log_path).rows) {
    if (r.t_s >= end_t - 1e-9) {
      EXPECT_EQ(r.cmd_left_mm_s.value_or(1), 0.0) << "moving after the match end at " << r.t_s;
    }
  }
}

// Bad input on the socket: every bad line gets its rejection, floods are answered line for line
// (or `busy`), a client past the limit is turned away, one that reads nothing is dropped, and
// nothing moves that was not commanded; a strategy silent past --strategy-timeout-s loses its
// goal.
TEST_F(ServiceEndToEnd, BadInputFloodsAndSilenceAreContained) {
  const fs::path dir = dir_ / "bad";
  fs::create_directories(dir);
  const std::string socket = (dir / "nav.sock").string();
  const std::string log_path = (dir / "log.csv").string();
  const pid_t pid = nav::test::spawn_process(
      {NAV_RUN_BIN, bundle_, "--start", "400,1000,0", "--serve", socket, "--sim-speed", "5",
       "--strategy-timeout-s", "0.5", "--log", log_path},
      (dir / "out").string());
  ASSERT_GT(pid, 0);
  {
    Strategy s(socket);
    // Each bad line: one rejection, with the id when it could be read.
    const std::vector<std::string> bad = {
        "not json",
        "{}",
        R"({"cmd":"goto","id":1})",
        R"({"cmd":"goto","id":2,"goal":[1,2,3,4]})",
        R"({"cmd":"goto","id":3,"goal":"corner_a","speed":9})",
        R"({"cmd":"fly","id":4})",
        R"({"cmd":"set_pose","id":5,"pose":"here"})",
        R"({"cmd":"goto","id":6,"goal":"nowhere"})",
        R"({"cmd":"set_shape","id":7,"shape":"wings"})",
        R"({"cmd":"goto","id":8,"goal":[400,1000],"shape":"wings"})",
        R"({"cmd":"goto","id":9,"goal":[-5000,1000]})",
        R"({"cmd":"cancel","id":10})",
        R"({"cmd":"start","id":11})",
        std::string(10000, 'x'),
        "[" + std::string(3000, '[') + "]",
    };
    for (const std::string& line : bad) s.send_raw(line);
    int rejected = 0;
    for (std::size_t i = 0; i < bad.size(); ++i) {
      const json e = s.next_event(5.0);
      if (!e.is_null() && e["event"] == "rejected") ++rejected;
    }
    EXPECT_EQ(rejected, static_cast<int>(bad.size()));
    // A flood of 2000 status requests in one write: 2000 replies.
    std::string flood;
    for (int i = 0; i < 2000; ++i)
      flood += R"({"cmd":"status","id":)" + std::to_string(100 + i) + "}\n";
    flood.pop_back();
    s.send_raw(flood);
    int replies = 0;
    bool moving = false;
    for (int i = 0; i < 2000; ++i) {
      const json e = s.next_event(5.0);
      if (e.is_null()) break;
      if (e["event"] == "status") {
        ++replies;
        moving = moving || e["moving"].get<bool>();
      }
    }
    EXPECT_EQ(replies, 2000);
    EXPECT_FALSE(moving);
    // A burst of 200 stops: each one accepted or busy, none lost.
    std::string stops;
    for (int i = 0; i < 200; ++i)
      stops += R"({"cmd":"stop","id":)" + std::to_string(5000 + i) + "}\n";
    stops.pop_back();
    s.send_raw(stops);
    int answered = 0, busy = 0;
    for (int i = 0; i < 200; ++i) {
      const json e = s.next_event(5.0);
      if (e.is_null()) break;
      ++answered;
      if (e["event"] == "rejected" && e["reason"] == "busy") ++busy;
    }
    EXPECT_EQ(answered, 200);
    std::printf("200 stops at once: %d busy\n", busy);
    // Four clients at most: the fifth is told so and closed.
    std::vector<std::unique_ptr<Strategy>> more;
    for (int i = 0; i < 3; ++i) more.push_back(std::make_unique<Strategy>(socket));
    nav::service::Client fifth(nav::service::parse_endpoint(socket));
    const std::optional<std::string> refusal = fifth.read_line(5.0);
    ASSERT_TRUE(refusal.has_value());
    EXPECT_NE(refusal->find("busy"), std::string::npos) << *refusal;
    more.clear();
    // A client that reads nothing is dropped once 1 MiB waits for it; the others go on.
    {
      nav::service::Client deaf(nav::service::parse_endpoint(socket));
      std::string many;
      for (int i = 0; i < 20000; ++i)
        many += R"({"cmd":"status","id":1})"
                "\n";
      many.pop_back();
      try {
        for (int k = 0; k < 5; ++k) deaf.send_line(many);
      } catch (const nav::Error&) {
        // dropped while sending: what we wanted
      }
    }
    EXPECT_FALSE(s.status().is_null());
    // Silence: a goal, then nothing for longer than the 0.5 s timeout.
    const std::int64_t goal = s.send({{"cmd", "goto"}, {"goal", "corner_b"}});
    const json e = s.wait(goal, {"reached", "failed"});
    ASSERT_FALSE(e.is_null());
    EXPECT_EQ(e["event"], "failed");
    EXPECT_EQ(e["reason"], "strategy_lost") << e.dump();
  }
  ::kill(pid, SIGTERM);
  EXPECT_EQ(nav::test::wait_process(pid, 20s), 0) << slurp((dir / "out").string());
  // Nothing moved but the one goal: no setpoint before it.
  const nav::map::Map map = nav::map::load_map_file(kMap);
  std::ifstream log(log_path);
  EXPECT_EQ(nav::test::check_log_contacts(map, log).contacts, 0);
}

}  // namespace
