// nav-run against nav-sim, two processes, over UDP (cannelloni) on 127.0.0.1 and over a pty
// (SLCAN), on the Eurobot table: the goal is reached and the true robot (nav-sim's log) never
// touches an obstacle or a table edge (exact predicates, independent of the controller's
// collision code); 10 % frame loss; SIGKILL of nav-run (the drives' watchdog stops them);
// nav-sim stopping (nav-run commands zero and exits 1); SIGINT (zero twice, then idle); the
// recorded candump -L log read by can-utils' log2long and replayed with --bus log:; the same run
// with CiA 402 and with mapped drives (--drives on both sides), and SIGKILL with CiA 402 drives.

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "free_port.hpp"
#include "nav/can/candump_log.hpp"
#include "nav/geometry/vec2.hpp"
#include "nav/map/load.hpp"
#include "nav/trajectory/log.hpp"
#include "process.hpp"
#include "true_contact.hpp"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

namespace {

constexpr double kWatchdogS = 0.1;  // nav-sim's default
const char* kStart = "400,500,0";   // the map's goals: start → target (2600, 500, 180)
const double kGoalX = 2600, kGoalY = 500;

// ---- processes

struct Process {
  pid_t pid = -1;
  std::string output;  // stdout + stderr file
};

Process spawn(const std::vector<std::string>& args, const std::string& output) {
  Process p;
  p.output = output;
  p.pid = nav::test::spawn_process(args, output);
  return p;
}

// Exit code, or -1 after `timeout` (the process is then killed).
int wait_exit(Process& p, std::chrono::duration<double> timeout) {
  if (p.pid <= 0) return -1;
  const int rc = nav::test::wait_process(p.pid, timeout);
  p.pid = -1;
  return rc;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool wait_for_text(const Process& p, const std::string& text, std::chrono::duration<double> t,
                   int count = 1) {
  const auto end = Clock::now() + t;
  while (Clock::now() < end) {
    const std::string s = slurp(p.output);
    int n = 0;
    for (std::size_t at = s.find(text); at != std::string::npos; at = s.find(text, at + 1)) ++n;
    if (n >= count) return true;
    std::this_thread::sleep_for(5ms);
  }
  return false;
}

struct Guard {  // never leave a process behind
  std::vector<Process*> procs;
  ~Guard() {
    for (Process* p : procs) {
      if (p->pid > 0) {
        ::kill(p->pid, SIGKILL);
        ::waitpid(p->pid, nullptr, 0);
      }
    }
  }
};

// ---- the exact contact check (tests/support/true_contact.hpp, shared with the scenario suite)

const nav::map::Map& eurobot_map() {
  static const nav::map::Map m =
      nav::map::load_map_file(std::string(NAV_SOURCE_DIR) + "/maps/eurobot.yaml");
  return m;
}

struct Row {
  double t, x, y, theta, v_left, v_right, cmd_left, cmd_right;
  std::string status;
  double opp_x = NAN, opp_y = NAN;  ///< nav-sim's scripted opponent, its true centre
};

std::vector<Row> read_log(const std::string& path) {
  std::vector<Row> rows;
  for (const nav::trajectory::Row& r : nav::trajectory::read_csv(path).rows) {
    rows.push_back({r.t_s, r.pose.x_mm, r.pose.y_mm, r.pose.theta_rad, r.v_left_mm_s,
                    r.v_right_mm_s, r.cmd_left_mm_s.value_or(NAN), r.cmd_right_mm_s.value_or(NAN),
                    r.status});
    if (r.opponent) {
      rows.back().opp_x = r.opponent->x;
      rows.back().opp_y = r.opponent->y;
    }
  }
  return rows;
}

// Logged poses at which the true robot outline (default shape) touches an obstacle, leaves the
// open table or touches nav-sim's scripted opponent (its true disc of 150 mm).
int contacts(const std::vector<Row>& rows) {
  int n = 0;
  for (const Row& r : rows) {
    n += nav::test::touched_at(eurobot_map(), "default", {r.x, r.y, r.theta}, {r.opp_x, r.opp_y})
                 .empty()
             ? 0
             : 1;
  }
  return n;
}

// ---- CAN log analysis (ODrive nodes 0 and 1, config/drives-odrive.yaml)

struct Frame {
  double t;
  std::uint32_t id;
  std::string data;  // hex
};

std::vector<Frame> read_can_log(const std::string& path) {
  std::vector<Frame> out;
  for (const nav::can::LogRecord& r : nav::can::read_candump_log(path)) {
    char hex[17] = {};
    for (int i = 0; i < r.frame.dlc; ++i) std::snprintf(hex + 2 * i, 3, "%02X", r.frame.data[i]);
    out.push_back({1e-6 * static_cast<double>(r.wall_us), r.frame.id, r.frame.rtr ? "R" : hex});
  }
  return out;
}

bool from_drive(const Frame& f) { return (f.id & 0x1F) == 0x01 || (f.id & 0x1F) == 0x09; }
bool is_setpoint(const Frame& f, int node) {
  return f.id == (static_cast<std::uint32_t>(node) << 5 | 0x0D);
}
bool is_zero_setpoint(const Frame& f) {
  return f.data.substr(0, 8) == "00000000" || f.data.substr(0, 8) == "00000080";
}

// ---- fixture: the bundle, a directory, the two programs

class CanEndToEnd : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    bundle_ = (fs::temp_directory_path() / ("tablenav-e2e-bundle-" + std::to_string(::getpid())))
                  .string();
    Process p = spawn(
        {NAV_MAP_BIN, "build", std::string(NAV_SOURCE_DIR) + "/maps/eurobot.yaml", "-o", bundle_},
        bundle_ + ".out");
    ASSERT_EQ(wait_exit(p, 120s), 0) << slurp(bundle_ + ".out");
  }
  static void TearDownTestSuite() {
    fs::remove_all(bundle_);
    fs::remove(bundle_ + ".out");
  }
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = (fs::temp_directory_path() /
            ("tablenav-e2e-" + std::string(info->name()) + "-" + std::to_string(::getpid())))
               .string();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  std::string path(const std::string& name) const { return dir_ + "/" + name; }

  // nav-sim on udp:…, its nav-run peer spec in `run_bus`.
  Process start_sim_udp(std::string& run_bus, std::vector<std::string> extra = {},
                        const char* true_start = kStart) {
    const unsigned run_port = nav::test::free_udp_port(), sim_port = nav::test::free_udp_port();
    run_bus = "udp:127.0.0.1:" + std::to_string(sim_port) + ":" + std::to_string(run_port);
    std::vector<std::string> args{
        NAV_SIM_BIN,
        bundle_,
        "--bus",
        "udp:127.0.0.1:" + std::to_string(run_port) + ":" + std::to_string(sim_port),
        "--start",
        true_start,
        "--log",
        path("true.csv"),
        "--duration-s",
        "40"};
    args.insert(args.end(), extra.begin(), extra.end());
    Process p = spawn(args, path("sim.out"));
    EXPECT_TRUE(wait_for_text(p, "nav-sim: ready", 20s)) << slurp(p.output);
    return p;
  }
  Process start_run(const std::string& bus, std::vector<std::string> extra = {}) {
    std::vector<std::string> args{NAV_RUN_BIN, bundle_,         "--start",   kStart,
                                  "--goal",    "target",        "--bus",     bus,
                                  "--log",     path("run.csv"), "--can-log", path("can.log")};
    args.insert(args.end(), extra.begin(), extra.end());
    return spawn(args, path("run.out"));
  }
  // SIGTERM, exit 0, the true log complete.
  void stop_sim(Process& sim) {
    ::kill(sim.pid, SIGTERM);
    EXPECT_EQ(wait_exit(sim, 10s), 0) << slurp(sim.output);
  }
  void expect_reached_without_contact() {
    const std::vector<Row> rows = read_log(path("true.csv"));
    ASSERT_GT(rows.size(), 200U);
    EXPECT_EQ(contacts(rows), 0);
    const Row& last = rows.back();
    const double miss = std::hypot(last.x - kGoalX, last.y - kGoalY);
    std::printf("true final pose (%.1f, %.1f, %.1f deg), %.1f mm from the target, %zu poses\n",
                last.x, last.y, last.theta * 180 / M_PI, miss, rows.size());
    EXPECT_LT(miss, 100.0);
  }

  // After a SIGKILL of nav-run at `killed` (monotonic seconds): both drives disarm within
  // their watchdog of their last setpoint and of the kill, the wheels stop, no contact.
  void expect_watchdog_stop(Process& sim, double killed) {
    ASSERT_TRUE(wait_for_text(sim, "watchdog: disarmed", 5s, 2)) << slurp(sim.output);
    std::this_thread::sleep_for(1s);  // the wheels brake at their acceleration limit (< 0.6 s)
    stop_sim(sim);
    const std::string out = slurp(sim.output);
    // + one nav-sim step and its poll; under the sanitizers nav-sim's steps are slower.
#if defined(NAV_SANITIZED)
    constexpr double kSlack = 0.05;
#else
    constexpr double kSlack = 0.0;
#endif
    int found = 0;
    for (std::size_t p = out.find("watchdog: disarmed"); p != std::string::npos;
         p = out.find("watchdog: disarmed", p + 1)) {
      const std::size_t line_start = out.rfind('\n', p) + 1;
      double t = 0, mono = 0, after = 0;
      ASSERT_EQ(
          std::sscanf(out.c_str() + line_start, "nav-sim: t %lf s (monotonic %lf)", &t, &mono), 2);
      ASSERT_EQ(std::sscanf(out.c_str() + p, "watchdog: disarmed %lf", &after), 1);
      std::printf("drive disarmed %.3f s after its last setpoint, %.3f s after the SIGKILL\n",
                  after, mono - killed);
      EXPECT_LE(after, kWatchdogS + 0.02 + kSlack);
      EXPECT_LE(mono - killed, kWatchdogS + 0.03 + kSlack);
      ++found;
    }
    EXPECT_EQ(found, 2);
    // The robot was moving and its wheels then stopped.
    const std::vector<Row> rows = read_log(path("true.csv"));
    ASSERT_FALSE(rows.empty());
    EXPECT_EQ(rows.back().v_left, 0.0);
    EXPECT_EQ(rows.back().v_right, 0.0);
    EXPECT_EQ(contacts(rows), 0);
  }
  static std::string config_file(const std::string& name) {
    return std::string(NAV_SOURCE_DIR) + "/config/" + name;
  }

  static inline std::string bundle_;
  std::string dir_;
};

}  // namespace

// Issue #19, 2: 80 malformed datagrams sent to nav-run mid-run are counted and reported in
// its summary with the first reason; nav-sim reports its bus health too.
TEST_F(CanEndToEnd, MalformedDatagramsMidRunAreReportedInTheSummary) {
  std::string bus;
  Process sim = start_sim_udp(bus);
  Process run = start_run(bus);
  Guard g{{&sim, &run}};
  std::this_thread::sleep_for(1s);
  const int raw = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(raw, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<std::uint16_t>(std::stoi(bus.substr(bus.rfind(':') + 1))));
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const std::uint8_t bad[] = {2, 7, 0, 0, 0};  // op code 7
  for (int i = 0; i < 80; ++i) {
    ASSERT_EQ(::sendto(raw, bad, sizeof bad, 0, reinterpret_cast<sockaddr*>(&to), sizeof to), 5);
  }
  ::close(raw);
  ASSERT_EQ(wait_exit(run, 40s), 0) << slurp(run.output) << slurp(sim.output);
  stop_sim(sim);
  const std::string ro = slurp(run.output), so = slurp(sim.output);
  std::printf("%s%s", ro.c_str(), so.c_str());
  EXPECT_NE(ro.find(" frames received, 80 malformed (first: op code is not DATA), 0 error "
                    "frames, 0 sequence gaps"),
            std::string::npos);
  EXPECT_NE(ro.find("udp0: bus health: "), std::string::npos);
  EXPECT_NE(so.find("nav-sim: udp0: bus health: "), std::string::npos);
  EXPECT_NE(so.find(", 0 malformed, 0 error frames, 0 sequence gaps"), std::string::npos);
}

TEST_F(CanEndToEnd, UdpReachesTheGoalWithoutContact) {
  std::string bus;
  Process sim = start_sim_udp(bus);
  Process run = start_run(bus);
  Guard g{{&sim, &run}};
  const auto t0 = Clock::now();
  ASSERT_EQ(wait_exit(run, 40s), 0) << slurp(run.output) << slurp(sim.output);
  std::printf("nav-run over UDP: %.2f s\n%s",
              std::chrono::duration<double>(Clock::now() - t0).count(), slurp(run.output).c_str());
  stop_sim(sim);
  expect_reached_without_contact();
  // Zero went out before the first enable request, on both wheels.
  const std::vector<Frame> frames = read_can_log(path("can.log"));
  bool zero[2] = {false, false};
  for (const Frame& f : frames) {
    if (f.id == 0x07 || f.id == 0x27) {  // Set_Axis_State
      EXPECT_TRUE(zero[0] && zero[1]) << "enable before zero";
      break;
    }
    for (int n = 0; n < 2; ++n) {
      if (is_setpoint(f, n)) zero[n] = zero[n] || is_zero_setpoint(f);
    }
  }
}

// In real time the final miss depends on the machine's scheduling (27 mm once under the
// sanitizers, 9-11 mm otherwise); uncorrected, the start error alone would leave about 80 mm.
constexpr double kSensingMiss_mm = 40.0;

// The match's sensors end to end (docs/sensing.md): nav-sim's robot truly starts 30 mm and 2
// degrees off the pose nav-run is told, its simulated localisation (10 Hz, 5 mm, 50 ms late) and
// detector (an opponent crossing the way) report to nav-run as a real sensor would: JSON
// datagrams to the UDP endpoint, or CAN frames on the SLCAN link. The estimate is corrected
// (dead reckoning would stay 30 mm off), the goal reached (kSensingMiss_mm), nothing touched.
TEST_F(CanEndToEnd, SensingOverUdpCorrectsAStartErrorAndSeesTheOpponent) {
  const unsigned sensor_port = nav::test::free_udp_port();
  std::ofstream(path("sensors.yaml"))
      << "format: tablenav-sensors/1\nudp: {port: " << sensor_port << "}\n";
  const std::string params = std::string(NAV_SOURCE_DIR) + "/tests/scenarios/params/sensing.yaml";
  const std::string opponent =
      std::string(NAV_SOURCE_DIR) + "/tests/scenarios/opponent-crossing.yaml";
  std::string bus;
  Process sim = start_sim_udp(
      bus, {"--params", params, "--sensors", path("sensors.yaml"), "--opponent", opponent},
      "430,520,2");
  Process run = start_run(bus, {"--sensors", path("sensors.yaml")});
  Guard g{{&sim, &run}};
  ASSERT_EQ(wait_exit(run, 40s), 0) << slurp(run.output) << slurp(sim.output);
  const std::string said = slurp(run.output);
  std::printf("%s", said.c_str());
  stop_sim(sim);
  EXPECT_NE(said.find("1 tracks started"), std::string::npos) << said;
  EXPECT_NE(said.find("udp "), std::string::npos) << said;
  EXPECT_NE(slurp(sim.output).find("messages sent over udp"), std::string::npos);
  const std::vector<Row> rows = read_log(path("true.csv"));
  ASSERT_GT(rows.size(), 200U);
  EXPECT_EQ(contacts(rows), 0);
  EXPECT_TRUE(std::isfinite(rows.back().opp_x)) << "nav-sim logs the opponent's true place";
  EXPECT_LT(std::hypot(rows.back().x - kGoalX, rows.back().y - kGoalY), kSensingMiss_mm);
}

TEST_F(CanEndToEnd, SensingOverSlcanCorrectsAStartErrorAndSeesTheOpponent) {
  const std::string link = path("slcan.tty");
  const std::string sensors = std::string(NAV_SOURCE_DIR) + "/config/sensors-can.yaml";
  Process sim = spawn(
      {NAV_SIM_BIN, bundle_, "--bus", "slcan:pty", "--pty-link", link, "--start", "430,520,2",
       "--log", path("true.csv"), "--duration-s", "40", "--params",
       std::string(NAV_SOURCE_DIR) + "/tests/scenarios/params/sensing.yaml", "--sensors", sensors,
       "--opponent", std::string(NAV_SOURCE_DIR) + "/tests/scenarios/opponent-crossing.yaml"},
      path("sim.out"));
  Process run;  // before the guard, which outlives it otherwise (stack-use-after-scope)
  Guard g{{&sim, &run}};
  ASSERT_TRUE(wait_for_text(sim, "nav-sim: ready", 20s)) << slurp(sim.output);
  run = start_run("slcan:" + link, {"--sensors", sensors});
  ASSERT_EQ(wait_exit(run, 40s), 0) << slurp(run.output) << slurp(sim.output);
  const std::string said = slurp(run.output);
  std::printf("%s", said.c_str());
  stop_sim(sim);
  EXPECT_NE(said.find("1 tracks started"), std::string::npos) << said;
  EXPECT_EQ(said.find("can 0 sensor frames"), std::string::npos) << said;
  const std::vector<Row> rows = read_log(path("true.csv"));
  ASSERT_GT(rows.size(), 200U);
  EXPECT_EQ(contacts(rows), 0);
  EXPECT_LT(std::hypot(rows.back().x - kGoalX, rows.back().y - kGoalY), kSensingMiss_mm);
}

TEST_F(CanEndToEnd, RecordedLogIsReadByLog2longAndReplays) {
  std::string bus;
  Process sim = start_sim_udp(bus);
  Process run = start_run(bus);
  Process replay;  // started below; before the guard, which must not outlive it
  Guard g{{&sim, &run, &replay}};
  ASSERT_EQ(wait_exit(run, 40s), 0) << slurp(run.output);
  stop_sim(sim);
  // can-utils reads it: log2long prints one line per frame.
  Process l2l = spawn({"/bin/sh", "-c", "log2long < '" + path("can.log") + "'"}, path("long.txt"));
  ASSERT_EQ(wait_exit(l2l, 20s), 0) << slurp(path("long.txt"));
  const std::vector<Frame> recorded = read_can_log(path("can.log"));
  std::size_t long_lines = 0;
  {
    std::ifstream in(path("long.txt"));
    for (std::string line; std::getline(in, line);)
      long_lines += line.find("udp0") != std::string::npos;
  }
  EXPECT_EQ(long_lines, recorded.size());
  // Replayed with --bus log:, nav-run steps through the recorded cycles on the log's clock:
  // each cycle sees the frames the recorded one saw, so the controller sends the recorded
  // commands bit for bit (nav-run checks every frame against the recording and says so) and
  // the trajectory log's commands and estimates repeat exactly, however loaded the machine.
  fs::rename(path("can.log"), path("recorded.log"));
  fs::rename(path("run.csv"), path("recorded.csv"));
  replay = start_run("log:" + path("recorded.log"));
  ASSERT_EQ(wait_exit(replay, 40s), 0) << slurp(replay.output);
  const std::string said = slurp(replay.output);
  std::printf("%s", said.c_str());
  const std::size_t at = said.find("replay: ");
  ASSERT_NE(at, std::string::npos) << said;
  std::size_t matched = 0, cycles = 0, differ = 1, sent = 0, left = 1;
  ASSERT_EQ(
      std::sscanf(
          said.c_str() + at,
          "replay: %zu of %zu recorded cycles sent as recorded (%zu of %zu frames differ, %zu",
          &matched, &cycles, &differ, &sent, &left),
      5)
      << said;
  EXPECT_GT(cycles, 200U);
  EXPECT_EQ(matched, cycles);
  EXPECT_EQ(differ, 0U);
  EXPECT_EQ(left, 0U) << "every recorded send replayed";
  EXPECT_GE(sent, 2 * cycles);  // both wheels' setpoints every cycle
  const std::vector<Row> a = read_log(path("recorded.csv")), b = read_log(path("run.csv"));
  ASSERT_GT(a.size(), 200U);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].cmd_left, b[i].cmd_left) << "cycle " << i;
    ASSERT_EQ(a[i].cmd_right, b[i].cmd_right) << "cycle " << i;
    ASSERT_EQ(a[i].x, b[i].x) << "cycle " << i;  // the estimate: no truth over CAN
    ASSERT_EQ(a[i].y, b[i].y) << "cycle " << i;
  }
}

TEST_F(CanEndToEnd, SlcanOverAPtyReachesTheGoalWithoutContact) {
  const std::string link = path("slcan.tty");
  Process sim = spawn({NAV_SIM_BIN, bundle_, "--bus", "slcan:pty", "--pty-link", link, "--start",
                       kStart, "--log", path("true.csv"), "--duration-s", "40"},
                      path("sim.out"));
  Process run;  // before the guard, which outlives it otherwise (stack-use-after-scope)
  Guard g{{&sim, &run}};
  ASSERT_TRUE(wait_for_text(sim, "nav-sim: ready", 20s)) << slurp(sim.output);
  run = start_run("slcan:" + link);
  ASSERT_EQ(wait_exit(run, 40s), 0) << slurp(run.output) << slurp(sim.output);
  std::printf("%s", slurp(run.output).c_str());
  stop_sim(sim);
  expect_reached_without_contact();
  EXPECT_FALSE(fs::exists(link)) << "nav-sim removes its link";
}

TEST_F(CanEndToEnd, TenPercentFrameLossStillCompletesSafely) {
  // A lossy link: staleness after 6 periods instead of 3, or three encoder frames lost in a row
  // (p = 0.001 per frame at 10 % loss) would stop the run.
  std::string cfg = slurp(std::string(NAV_SOURCE_DIR) + "/config/drives-odrive.yaml");
  const std::size_t at = cfg.find("stale_periods: 3");
  ASSERT_NE(at, std::string::npos);
  cfg.replace(at, 16, "stale_periods: 6");
  std::ofstream(path("lossy.yaml")) << cfg;
  std::string bus;
  Process sim =
      start_sim_udp(bus, {"--drives", path("lossy.yaml"), "--drop-rate", "0.1", "--seed", "5"});
  Process run = start_run(bus, {"--drives", path("lossy.yaml")});
  Guard g{{&sim, &run}};
  const int rc = wait_exit(run, 40s);
  std::printf("%s", slurp(run.output).c_str());
  stop_sim(sim);
  std::printf("%s", slurp(sim.output).c_str());
  const std::vector<Row> rows = read_log(path("true.csv"));
  EXPECT_EQ(contacts(rows), 0);
  if (rc != 0) {  // a safe stop is acceptable, anything else is not
    EXPECT_EQ(rc, 1);
    EXPECT_NE(slurp(run.output).find("drives stopped"), std::string::npos);
  }
#if !defined(NAV_SANITIZED)
  // Under the sanitizers a cycle is several times slower: with 10 % of setpoints lost the axes'
  // 0.1 s watchdog may then disarm them, and the safe stop above is the right outcome.
  EXPECT_EQ(rc, 0) << "expected to complete";
#endif
  const std::string so = slurp(sim.output);
  const std::size_t fd = so.find(" frames dropped");
  ASSERT_NE(fd, std::string::npos) << so;
  const std::size_t num = so.rfind(' ', fd - 1) + 1;
  EXPECT_GT(std::stoul(so.substr(num, fd - num)), 100U) << "frames were lost";
}

TEST_F(CanEndToEnd, SigkillOfNavRunStopsTheDrivesWithinTheirWatchdog) {
  std::string bus;
  Process sim = start_sim_udp(bus);
  Process run = start_run(bus);
  Guard g{{&sim, &run}};
  ASSERT_TRUE(wait_for_text(sim, "closed-loop", 20s, 2)) << slurp(sim.output);
  std::this_thread::sleep_for(1s);  // driving at speed
  ::kill(run.pid, SIGKILL);
  const double killed = std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
  EXPECT_EQ(wait_exit(run, 5s), 128 + SIGKILL);
  expect_watchdog_stop(sim, killed);
}

// --- the same nav-run and nav-sim with the other protocols (--drives on both sides)

TEST_F(CanEndToEnd, Cia402OverUdpReachesTheGoalWithoutContact) {
  const std::string drives = config_file("drives-cia402.yaml");
  std::string bus;
  Process sim = start_sim_udp(bus, {"--drives", drives});
  Process run = start_run(bus, {"--drives", drives});
  Guard g{{&sim, &run}};
  ASSERT_EQ(wait_exit(run, 40s), 0) << slurp(run.output) << slurp(sim.output);
  std::printf("%s", slurp(run.output).c_str());
  ASSERT_TRUE(wait_for_text(sim, ": ready to switch on", 5s, 4)) << slurp(sim.output);
  stop_sim(sim);
  std::printf("%s", slurp(sim.output).c_str());
  expect_reached_without_contact();
  const std::string so = slurp(sim.output);
  EXPECT_EQ(so.find("watchdog", so.find('\n')), std::string::npos) << "shut down, not watchdogged";
  // nodes 1 and 2: RPDO1 with zero velocity before the first NMT command, the set-up over SDO
  // confirmed write by write, then operation enabled.
  const std::vector<Frame> frames = read_can_log(path("can.log"));
  bool zero[2] = {false, false};
  int sdo_ok[2] = {0, 0};
  for (const Frame& f : frames) {
    if (f.id == 0x000) {
      EXPECT_TRUE(zero[0] && zero[1]) << "NMT before zero";
      break;
    }
    for (int n = 0; n < 2; ++n) {
      if (f.id == 0x201U + static_cast<unsigned>(n))
        zero[n] = zero[n] || f.data.substr(4, 8) == "00000000";
    }
  }
  for (const Frame& f : frames) {
    if ((f.id == 0x581 || f.id == 0x582) && f.data.substr(0, 2) == "60") ++sdo_ok[f.id - 0x581];
    EXPECT_FALSE((f.id == 0x581 || f.id == 0x582) && f.data.substr(0, 2) == "80")
        << "SDO abort " << f.data;
  }
  // 24 PDO set-up writes, the heartbeat consumer (0x1016) and 0x6007 (issue #19, 6).
  EXPECT_GE(sdo_ok[0], 26) << "every set-up write confirmed (a retry may be confirmed twice)";
  EXPECT_GE(sdo_ok[1], 26);
  // The identity read first: 0x1000 is the first request to each node, 0x1008 comes in
  // segments (initiate reply 0x41), the host's heartbeat (0x77F) goes out.
  int heartbeats = 0;
  bool first_request[2] = {true, true}, segmented[2] = {false, false};
  for (const Frame& f : frames) {
    for (int n = 0; n < 2; ++n) {
      if (f.id == 0x601U + static_cast<unsigned>(n) && first_request[n]) {
        EXPECT_EQ(f.data.substr(0, 8), "40001000") << "first SDO request: upload of 0x1000";
        first_request[n] = false;
      }
      if (f.id == 0x581U + static_cast<unsigned>(n) && f.data.substr(0, 8) == "41081000")
        segmented[n] = true;
    }
    heartbeats += f.id == 0x77F ? 1 : 0;
  }
  EXPECT_TRUE(segmented[0] && segmented[1]) << "0x1008 uploaded in segments";
  EXPECT_GT(heartbeats, 100) << "the host's heartbeat, once a cycle";
}

TEST_F(CanEndToEnd, MappedDrivesOverUdpReachTheGoalWithoutContact) {
  const std::string drives = config_file("drives-mapped.yaml");
  std::string bus;
  Process sim = start_sim_udp(bus, {"--drives", drives});
  Process run = start_run(bus, {"--drives", drives});
  Guard g{{&sim, &run}};
  ASSERT_EQ(wait_exit(run, 40s), 0) << slurp(run.output) << slurp(sim.output);
  std::printf("%s", slurp(run.output).c_str());
  stop_sim(sim);
  std::printf("%s", slurp(sim.output).c_str());
  expect_reached_without_contact();
  // One setpoint frame for both wheels (0x300, 4 bytes), zero first and last; the three
  // feedback frames came from nav-sim.
  const std::vector<Frame> frames = read_can_log(path("can.log"));
  std::vector<std::string> setpoints;
  std::map<std::uint32_t, int> feedback;
  for (const Frame& f : frames) {
    if (f.id == 0x300) setpoints.push_back(f.data);
    if (f.id == 0x310 || f.id == 0x311 || f.id == 0x18FF0001) ++feedback[f.id];
  }
  ASSERT_GT(setpoints.size(), 100U);
  EXPECT_EQ(setpoints.front(), "00000000");
  EXPECT_EQ(setpoints.back(), "00000000");
  EXPECT_NE(std::find_if(setpoints.begin(), setpoints.end(),
                         [](const std::string& d) { return d != "00000000"; }),
            setpoints.end());
  EXPECT_GT(feedback[0x310], 100);
  EXPECT_GT(feedback[0x311], 100);
  EXPECT_GT(feedback[0x18FF0001], 10);
}

TEST_F(CanEndToEnd, SigkillOfNavRunStopsTheCia402DrivesWithinTheirWatchdog) {
  const std::string drives = config_file("drives-cia402.yaml");
  std::string bus;
  Process sim = start_sim_udp(bus, {"--drives", drives});
  Process run = start_run(bus, {"--drives", drives});
  Guard g{{&sim, &run}};
  ASSERT_TRUE(wait_for_text(sim, ": operation enabled", 20s, 2)) << slurp(sim.output);
  std::this_thread::sleep_for(1s);  // driving at speed
  ::kill(run.pid, SIGKILL);
  const double killed = std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
  EXPECT_EQ(wait_exit(run, 5s), 128 + SIGKILL);
  expect_watchdog_stop(sim, killed);
  const std::vector<Row> rows = read_log(path("true.csv"));
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows.back().status, "watchdog/watchdog");
}

TEST_F(CanEndToEnd, StoppingNavSimMakesNavRunCommandZeroAndExit1) {
  std::string bus;
  Process sim = start_sim_udp(bus);
  Process run = start_run(bus);
  Guard g{{&sim, &run}};
  ASSERT_TRUE(wait_for_text(sim, "closed-loop", 20s, 2)) << slurp(sim.output);
  std::this_thread::sleep_for(1s);
  ::kill(sim.pid, SIGKILL);
  const auto killed = Clock::now();
  EXPECT_EQ(wait_exit(sim, 5s), 128 + SIGKILL);
  const int rc = wait_exit(run, 10s);
  const double exit_after = std::chrono::duration<double>(Clock::now() - killed).count();
  const std::string out = slurp(run.output);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("drives stopped: stale"), std::string::npos) << out;
  // In nav-run's CAN log: after the last frame from the drives, at most 3 cycles of setpoints
  // until zero on both wheels, then only zero, then idle.
  const std::vector<Frame> frames = read_can_log(path("can.log"));
  std::size_t last_rx = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (from_drive(frames[i])) last_rx = i;
  }
  int cycles = 0, first_zero = -1;
  bool nonzero_after_zero = false, idle[2] = {false, false};
  for (std::size_t i = last_rx + 1; i < frames.size(); ++i) {
    const Frame& f = frames[i];
    if (is_setpoint(f, 1)) {
      ++cycles;
      if (is_zero_setpoint(f) && first_zero < 0) first_zero = cycles;
      if (!is_zero_setpoint(f) && first_zero >= 0) nonzero_after_zero = true;
    }
    if (is_setpoint(f, 0) && first_zero >= 0 && !is_zero_setpoint(f)) nonzero_after_zero = true;
    if ((f.id == 0x07 || f.id == 0x27) && f.data == "01000000") idle[f.id == 0x27] = true;
  }
  std::printf(
      "zero on the %d. cycle after the last drive frame; nav-run exited %.3f s after "
      "nav-sim was killed (%d setpoint cycles after the last drive frame)\n",
      first_zero, exit_after, cycles);
  EXPECT_GE(first_zero, 1);
  EXPECT_LE(first_zero, 3);
  EXPECT_FALSE(nonzero_after_zero);
  EXPECT_TRUE(idle[0] && idle[1]);
  // Stale after 3 encoder periods, then the stop and the shutdown (zero twice, idle): a few
  // cycles; generous for a loaded machine.
  EXPECT_LE(exit_after, 0.5);
}

TEST_F(CanEndToEnd, SigintMakesNavRunSendZeroTwiceThenIdle) {
  std::string bus;
  Process sim = start_sim_udp(bus);
  Process run = start_run(bus);
  Guard g{{&sim, &run}};
  ASSERT_TRUE(wait_for_text(sim, "closed-loop", 20s, 2)) << slurp(sim.output);
  std::this_thread::sleep_for(1s);
  ::kill(run.pid, SIGINT);
  EXPECT_EQ(wait_exit(run, 10s), 1);
  const std::string out = slurp(run.output);
  EXPECT_NE(out.find("interrupted"), std::string::npos) << out;
  ASSERT_TRUE(wait_for_text(sim, ": idle", 5s, 2)) << slurp(sim.output);
  stop_sim(sim);
  EXPECT_EQ(slurp(sim.output).find("watchdog: disarmed"), std::string::npos)
      << "idled by nav-run, not by the watchdog";
  // The log: the last setpoints before idle are zero, at least twice per wheel, and both axes
  // are idled after them.
  const std::vector<Frame> frames = read_can_log(path("can.log"));
  std::size_t idle_at = frames.size();
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if ((frames[i].id == 0x07 || frames[i].id == 0x27) && frames[i].data == "01000000") {
      idle_at = i;
      break;
    }
  }
  ASSERT_LT(idle_at, frames.size());
  for (int n = 0; n < 2; ++n) {
    int zeros = 0;
    for (std::size_t i = idle_at; i-- > 0;) {
      if (!is_setpoint(frames[i], n)) continue;
      if (!is_zero_setpoint(frames[i])) break;
      ++zeros;
    }
    EXPECT_GE(zeros, 2) << "node " << n;
  }
  for (std::size_t i = idle_at; i < frames.size(); ++i) {
    if (is_setpoint(frames[i], 0) || is_setpoint(frames[i], 1)) {
      ADD_FAILURE() << "setpoint after idle";
      break;
    }
  }
  EXPECT_TRUE(fs::exists(path("run.csv"))) << "the trajectory log is complete";
  EXPECT_EQ(contacts(read_log(path("true.csv"))), 0);
}

TEST_F(CanEndToEnd, BadBusAndMissingSocketcanExit2) {
  Process bad = start_run("bogus:x");
  EXPECT_EQ(wait_exit(bad, 20s), 2);
  EXPECT_NE(slurp(bad.output).find("bad bus 'bogus:x'"), std::string::npos) << slurp(bad.output);
  Process sc = start_run("socketcan:tablenav0");
  EXPECT_EQ(wait_exit(sc, 20s), 2);
  const std::string msg = slurp(sc.output);
  EXPECT_NE(msg.find("socketcan:tablenav0"), std::string::npos) << msg;
  std::printf("%s", msg.c_str());
  Process sim =
      spawn({NAV_SIM_BIN, bundle_, "--bus", "log:x.log", "--start", kStart}, path("sim.out"));
  EXPECT_EQ(wait_exit(sim, 20s), 2);
}
