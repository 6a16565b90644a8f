// nav-run's options as a library call (nav/cli/nav_run.hpp), and its failure path on a real
// bus: an error after the drives exist commands them to zero before nav-run returns.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <sstream>

#include "nav/can/cannelloni.hpp"
#include "nav/can/odrive.hpp"
#include "nav/cli/nav_map.hpp"
#include "nav/cli/nav_run.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

class CliRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new nav::test::ScratchDir("cli-run");
    nav::cli::BuildOptions b;
    b.map_path = nav::test::source_path("maps/u-trap.yaml");
    b.output_dir = (dir_->path() / "bundle").string();
    b.resolution_mm = 50.0;
    std::ostringstream out, err;
    ASSERT_EQ(nav::cli::run_build(b, out, err), 0) << err.str();
  }
  static void TearDownTestSuite() { delete dir_; }
  static nav::cli::NavRunOptions options() {
    nav::cli::NavRunOptions o;
    o.bundle = (dir_->path() / "bundle").string();
    o.start = "500,1000,0";
    o.goal = "target";
    return o;
  }
  static nav::test::ScratchDir* dir_;
};
nav::test::ScratchDir* CliRun::dir_ = nullptr;

TEST_F(CliRun, BadInputIsExit2BeforeAnyWork) {
  std::ostringstream out, err;
  nav::cli::NavRunOptions o = options();
  o.bundle = "/nonexistent";  // never read: the start pose is checked first
  o.start = "500, 1000";
  EXPECT_EQ(nav::cli::run_nav_run(o, out, err), 2);
  EXPECT_EQ(err.str(), "nav-run: error: --start '500, 1000': expected X,Y,DEG (mm, mm, degrees)\n");
  err.str("");
  o = options();
  o.ranking = "best";
  EXPECT_EQ(nav::cli::run_nav_run(o, out, err), 2);
  EXPECT_EQ(err.str(), "nav-run: error: --ranking 'best': expected dwa or gdwa-rhc\n");
}

TEST_F(CliRun, SimulatedRunReachesTheGoal) {
  std::ostringstream out, err;
  nav::cli::NavRunOptions o = options();
  o.log = (dir_->path() / "run.csv").string();
  EXPECT_EQ(nav::cli::run_nav_run(o, out, err), 0) << err.str();
  EXPECT_TRUE(fs::exists(o.log));
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir_->path())) files += e.is_regular_file();
  EXPECT_EQ(files, 1U);  // the log, no temporary file beside it
}

// The match's sensors with --bus sim: sim.localisation and sim.detector in the parameters,
// the margin keys, two --opponent files; bad spellings are exit 2 with the file's location.
TEST_F(CliRun, SimulatedSensorsAndTheirParameters) {
  const fs::path params = dir_->path() / "sensing.yaml";
  nav::test::write_file(params,
                        "sim:\n"
                        "  localisation: {rate_hz: 10, sigma_mm: 5, latency_s: 0.05}\n"
                        "  detector: {rate_hz: 10, sigma_mm: 15, latency_s: 0.08}\n"
                        "  start_error: [20, -15, 1]\n"
                        "path: {margin_sigma_k: 2, max_safety_margin_mm: 25}\n"
                        "controller: {disc_dwell_s: 1.5, max_disc_checks: 8}\n");
  const fs::path opponent = dir_->path() / "opponent.yaml";
  nav::test::write_file(opponent,
                        "opponent: {radius_mm: 150, speed_mm_s: 0, accel_mm_s2: 1500,\n"
                        "           waypoints: [[2600, 1700]]}\n");
  std::ostringstream out, err;
  nav::cli::NavRunOptions o = options();
  o.params = params.string();
  o.opponents = {opponent.string(), opponent.string()};
  o.log = (dir_->path() / "sensing.csv").string();
  EXPECT_EQ(nav::cli::run_nav_run(o, out, err), 0) << err.str();
  EXPECT_NE(out.str().find("sensing: "), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("2 tracks started"), std::string::npos) << out.str();
  // The 20 mm start error is corrected by the localisation: the estimate ends near the truth.
  const std::string log = nav::test::read_file(o.log);
  EXPECT_NE(log.find("localised"), std::string::npos);
  nav::test::write_file(params, "path: {margin_sigma_k: -1}\n");
  err.str("");
  EXPECT_EQ(nav::cli::run_nav_run(o, out, err), 2);
  EXPECT_NE(err.str().find("sensing.yaml:1:"), std::string::npos) << err.str();
  o.params.clear();
  o.opponents.assign(5, opponent.string());
  err.str("");
  EXPECT_EQ(nav::cli::run_nav_run(o, out, err), 2);
  EXPECT_NE(err.str().find("at most 4 --opponent files"), std::string::npos) << err.str();
  nav::test::write_file(opponent, "opponent: {accel_mm_s2: -1, waypoints: [[2600, 1700]]}\n");
  o.opponents = {opponent.string()};
  err.str("");
  EXPECT_EQ(nav::cli::run_nav_run(o, out, err), 2);
  EXPECT_NE(err.str().find("opponent.accel_mm_s2"), std::string::npos) << err.str();
}

TEST_F(CliRun, AFailureAfterTheDrivesExistCommandsZero) {
  // The drives' end of a UDP bus (cannelloni framing); nav-run fails after making its drives,
  // when it cannot create its log.
  const auto base = static_cast<std::uint16_t>(30000 + ::getpid() % 20000);
  nav::can::UdpOptions drives_end;
  drives_end.remote_port = static_cast<std::uint16_t>(base + 1);
  drives_end.local_port = base;
  const auto bus = nav::can::open_udp(drives_end);
  std::ostringstream out, err;
  nav::cli::NavRunOptions o = options();
  o.bus = "udp:127.0.0.1:" + std::to_string(base) + ":" + std::to_string(base + 1);
  o.log = (dir_->path() / "no-such-dir" / "run.csv").string();
  EXPECT_EQ(nav::cli::run_nav_run(o, out, err), 2);
  EXPECT_NE(err.str().find(o.log + ": error: cannot create a temporary file"), std::string::npos)
      << err.str();
  // Both axes (nodes 0 and 1 of the built-in ODrive configuration) were sent 0 rev/s.
  bool zero[2] = {false, false};
  nav::can::RxBatch batch;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (!(zero[0] && zero[1]) && std::chrono::steady_clock::now() < until) {
    bus->poll(nav::can::from_seconds(0.05), batch);
    for (std::size_t k = 0; k < batch.frame_count; ++k) {
      float vel = 1.0f, torque = 1.0f;
      if (!nav::can::odrive::decode_set_input_vel(batch.frames[k], vel, torque)) continue;
      for (int node = 0; node < 2; ++node) {
        if (batch.frames[k].id ==
                nav::can::odrive::arbitration_id(node, nav::can::odrive::Command::set_input_vel) &&
            vel == 0.0f) {
          zero[node] = true;
        }
      }
    }
  }
  EXPECT_TRUE(zero[0]);
  EXPECT_TRUE(zero[1]);
}

// Issue #17: impossible goals and starts on maps/eurobot.yaml are refused before the first
// cycle: exit 2 naming the pose and the obstacle, no log left, the bus never opened.
class CliRunEurobot : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new nav::test::ScratchDir("cli-run-eurobot");
    nav::cli::BuildOptions b;
    b.map_path = nav::test::source_path("maps/eurobot.yaml");
    b.output_dir = (dir_->path() / "bundle").string();
    b.resolution_mm = 100.0;
    std::ostringstream out, err;
    ASSERT_EQ(nav::cli::run_build(b, out, err), 0) << err.str();
  }
  static void TearDownTestSuite() { delete dir_; }
  static nav::cli::NavRunOptions options(const std::string& goal) {
    nav::cli::NavRunOptions o;
    o.bundle = (dir_->path() / "bundle").string();
    o.start = "400,500,0";
    o.goal = goal;
    o.log = (dir_->path() / "run.csv").string();
    return o;
  }
  static std::size_t files_beside_bundle() {
    std::size_t n = 0;
    for (const auto& e : fs::directory_iterator(dir_->path())) n += e.is_regular_file();
    return n;
  }
  static nav::test::ScratchDir* dir_;
};
nav::test::ScratchDir* CliRunEurobot::dir_ = nullptr;

TEST_F(CliRunEurobot, ImpossibleGoalsAndStartsAreRefusedBeforeTheFirstCycle) {
  const auto refused = [](const nav::cli::NavRunOptions& o) {
    std::ostringstream out, err;
    const int rc = nav::cli::run_nav_run(o, out, err);
    EXPECT_EQ(out.str(), "");
    EXPECT_EQ(files_beside_bundle(), 0u);  // no log, no temporary file
    return std::make_pair(rc, err.str());
  };
  EXPECT_EQ(refused(options("1500,900")),
            std::make_pair(2, std::string("nav-run: error: goal 1 (1500, 900): the outline of "
                                          "shape 'default', grown by the 10 mm safety margin, "
                                          "overlaps obstacle 'totem' at every heading, anywhere "
                                          "within the 20 mm goal tolerance\n")));
  EXPECT_EQ(refused(options("1500,1040")),
            std::make_pair(2, std::string("nav-run: error: goal 1 (1500, 1040): the outline of "
                                          "shape 'default', grown by the 10 mm safety margin, "
                                          "overlaps obstacle 'totem' at every heading, anywhere "
                                          "within the 20 mm goal tolerance\n")));
  nav::cli::NavRunOptions o = options("target");
  o.start = "1500,900,0";
  EXPECT_EQ(refused(o), std::make_pair(2, std::string("nav-run: error: start (1500, 900, 0 deg): "
                                                      "the outline of shape 'default' overlaps "
                                                      "obstacle 'totem'\n")));
  EXPECT_EQ(refused(options("3100,500")),
            std::make_pair(2, std::string("nav-run: error: goal 1 (3100, 500): is outside the "
                                          "table (3000 x 2000 mm)\n")));
  // A mission: the second leg, with its own shape, is the impossible one.
  const fs::path mission = dir_->path() / "mission.yaml";
  nav::test::write_file(mission,
                        "mission:\n"
                        "  - {goal: target}\n"
                        "  - {goal: [1100, 1180, 90], shape: arm_open}\n");
  o = options("");
  o.mission = mission.string();
  const auto [rc, err] = [&] {
    std::ostringstream out, e;
    const int code = nav::cli::run_nav_run(o, out, e);
    return std::make_pair(code, e.str());
  }();
  fs::remove(mission);
  EXPECT_EQ(rc, 2);
  EXPECT_EQ(err,
            "nav-run: error: goal 2 (1100, 1180, 90 deg): the outline of shape 'arm_open', grown "
            "by the 10 mm safety margin, overlaps obstacle 'pillar_a' anywhere within the 20 mm "
            "goal tolerance\n");
  EXPECT_EQ(files_beside_bundle(), 0u);
}

TEST_F(CliRunEurobot, TheBusIsNeverOpenedForAnImpossibleGoal) {
  // The drives' end of a UDP bus: nothing arrives (nav-run stops before opening its end).
  const auto base = static_cast<std::uint16_t>(30000 + (::getpid() + 7) % 20000);
  nav::can::UdpOptions drives_end;
  drives_end.remote_port = static_cast<std::uint16_t>(base + 1);
  drives_end.local_port = base;
  const auto bus = nav::can::open_udp(drives_end);
  nav::cli::NavRunOptions o = options("1500,900");
  o.bus = "udp:127.0.0.1:" + std::to_string(base) + ":" + std::to_string(base + 1);
  std::ostringstream out, err;
  EXPECT_EQ(nav::cli::run_nav_run(o, out, err), 2);
  EXPECT_NE(err.str().find("overlaps obstacle 'totem' at every heading"), std::string::npos)
      << err.str();
  nav::can::RxBatch batch;
  bus->poll(nav::can::from_seconds(0.2), batch);
  EXPECT_EQ(batch.frame_count, 0u);
}

TEST_F(CliRunEurobot, AGoalThatFitsOnlyAtSomeHeadingsSaysWhichItEndsAt) {
  // 20 mm above the ledge: only the back may face it. The run itself (a docking
  // goal) is not this test's business: one second of it.
  nav::cli::NavRunOptions o = options("2650,1210");
  o.log.clear();
  o.time_limit_s = 1;
  std::ostringstream out, err;
  nav::cli::run_nav_run(o, out, err);
  EXPECT_EQ(out.str().rfind("goal 1 (2650, 1210): the outline fits only at some headings there; "
                            "the robot ends at ",
                            0),
            0u)
      << out.str();
  EXPECT_NE(out.str().find("the fitting heading nearest to the bearing it arrives on (17.5 deg)"),
            std::string::npos)
      << out.str();
}

TEST(CliBuild, OptionsAreCheckedBeforeTheMapIsRead) {
  nav::cli::BuildOptions b;
  b.map_path = "/nonexistent/map.yaml";
  b.output_dir = "/nonexistent/bundle";
  b.resolution_mm = 0.0;
  std::ostringstream out, err;
  EXPECT_EQ(nav::cli::run_build(b, out, err), 2);
  EXPECT_EQ(err.str(),
            "nav-map: error: --resolution-mm must be positive and --corridor-mm at least 0\n");
}
