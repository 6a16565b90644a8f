// Inputs the fuzzers (fuzz/, docs/testing.md) showed to crash, hang or exhaust memory, each fed
// through the public API and expected to fail with a clear nav::Error. The same bytes are kept in
// fuzz/corpus/<harness>/regress-*, so every fuzz smoke replays them as well.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "nav/can/candump_log.hpp"
#include "nav/can/drive_config.hpp"
#include "nav/can/loopback.hpp"
#include "nav/can/odrive.hpp"
#include "nav/can/wheel_drives.hpp"
#include "nav/cli/nav_map.hpp"
#include "nav/core/error.hpp"
#include "nav/drive/drive_session.hpp"
#include "nav/map/build.hpp"
#include "nav/map/bundle.hpp"
#include "nav/map/load.hpp"
#include "nav/planning/planning.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace nav;

namespace {

std::string planning_error(double resolution_mm) {
  const std::string path = test::source_path("maps/u-trap.yaml");
  const map::Map m = map::load_map_file(path);
  map::Bundle b = map::build_bundle(m, path, "");
  planning::PlanningBuildOptions o;
  o.resolution_mm = resolution_mm;
  try {
    planning::add_planning_artefacts(b, o);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// A positive but tiny --resolution-mm made a grid size that overflowed int (undefined
// behaviour) or asked for gigabytes: now a clear error before anything is allocated.
TEST(FuzzRegressions, NavGridResolutionTooFineIsAnError) {
  EXPECT_EQ(planning_error(1e-300),
            "an NF grid at 1e-300 mm would have 3e+303 x 2e+303 cells, more than "
            "the 16777216 allowed: give a coarser resolution");
  EXPECT_NE(planning_error(0.5).find("6000 x 4000 cells"), std::string::npos);
  EXPECT_EQ(planning_error(100.0), "") << "30 x 20 cells are fine";
}

TEST(FuzzRegressions, NavMapBuildWithATinyResolutionExits2AndWritesNothing) {
  const fs::path out_dir = fs::path(::testing::TempDir()) / "tablenav-fuzz-regress-resolution";
  fs::remove_all(out_dir);
  const std::string map = test::source_path("fuzz/corpus/tiny-map.yaml");
  const char* argv[] = {"nav-map",       "build",           map.c_str(), "-o",
                        out_dir.c_str(), "--resolution-mm", "1e-300"};
  std::ostringstream out, err;
  EXPECT_EQ(cli::nav_map_main(7, argv, out, err), 2);
  EXPECT_NE(err.str().find("give a coarser resolution"), std::string::npos) << err.str();
  EXPECT_FALSE(fs::exists(out_dir));
}

// A timestamp with more than six fractional digits overflowed the microsecond accumulator
// (signed overflow: undefined behaviour) before the digit count was checked.
TEST(FuzzRegressions, CandumpTimestampWithAnEndlessFraction) {
  can::LogRecord r;
  const char* reason = nullptr;
  EXPECT_FALSE(can::parse_candump_line(
      "(1700000000.0000000000000000000000000000000000000001) can0 001#00", r, &reason));
  EXPECT_STREQ(reason, "timestamp must have six fractional digits");
  const fs::path log = fs::path(::testing::TempDir()) / "tablenav-fuzz-regress-fraction.log";
  {
    std::ofstream out(log);
    out << "(1700000000.000000) can0 001#00\n(1700000000.00000000000000000000001) can0 001#00\n";
  }
  try {
    (void)can::read_candump_log(log.string());
    ADD_FAILURE() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              log.string() +
                  ":2:1: error: not a candump -L line: timestamp must have six "
                  "fractional digits");
  }
  fs::remove(log);
}

// An interface name with a NUL (or any control byte) was accepted, and LogWriter then wrote a
// different line back (the name cut at the NUL).
TEST(FuzzRegressions, CandumpInterfaceNameWithANul) {
  can::LogRecord r;
  const char* reason = nullptr;
  const std::string line(
      "(1700000000.400000) \xff\xff"
      "c\x05\0an0 1FFFFFFF#11.22.33",
      46);
  EXPECT_FALSE(can::parse_candump_line(line, r, &reason));
  EXPECT_STREQ(reason, "interface name must be printable ASCII");
  EXPECT_TRUE(can::parse_candump_line("(1700000000.400000) vcan0 1FFFFFFF#11.22.33", r, &reason));
  EXPECT_EQ(r.interface, "vcan0");
}

// A number too large for a double ("6e7968") made nlohmann::json throw out_of_range, not
// parse_error: it escaped read_bundle as a foreign exception instead of a nav::Error.
TEST(FuzzRegressions, BundleJsonNumberOverflowIsANavError) {
  const fs::path dir = fs::path(::testing::TempDir()) / "tablenav-fuzz-regress-overflow";
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    std::ofstream out(dir / "manifest.json");
    out << R"({"format": "tablenav-bundle/1", "files": [{"path": "map.json", "bytes": 6e7968}]})";
  }
  try {
    (void)map::read_bundle(dir.string());
    ADD_FAILURE() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              (dir / "manifest.json").string() +
                  ": error: not valid JSON ([json.exception.out_of_range.406] number overflow "
                  "parsing '6e7968'): the file is truncated or altered; rebuild it with nav-map "
                  "build");
  }
  fs::remove_all(dir);
}

// ODrive encoder estimates are float32: a NaN or infinite one became the wheel's position and
// speed, and would have poisoned the odometry. Such a frame is now no measurement at all.
TEST(FuzzRegressions, OdriveNonFiniteEncoderEstimatesAreNotOdometry) {
  can::CanFrame nan_pos = can::make_frame(0x009, {0xFF, 0xFF, 0xFF, 0xFF, 0, 0, 0x80, 0x3F});
  can::CanFrame inf_vel = can::make_frame(0x009, {0, 0, 0x80, 0x3F, 0, 0, 0x80, 0x7F});
  can::odrive::EncoderEstimates est;
  EXPECT_FALSE(can::odrive::decode_encoder_estimates(nan_pos, est));
  EXPECT_FALSE(can::odrive::decode_encoder_estimates(inf_vel, est));

  auto [host, drive] = can::make_loopback_pair();
  const can::DriveConfig config =
      can::load_drive_config_file(test::source_path("config/drives-odrive.yaml"));
  auto drives = can::make_wheel_drives(*host, config);
  ASSERT_EQ(drive->try_send(nan_pos), can::SendStatus::ok);
  ASSERT_EQ(drive->try_send(inf_vel), can::SendStatus::ok);
  drives->poll(can::Duration{0});
  EXPECT_FALSE(drives->feedback()[can::Wheel::left].has_odometry);
  // A finite estimate still counts.
  ASSERT_EQ(drive->try_send(can::make_frame(0x009, {0, 0, 0x80, 0x3F, 0, 0, 0, 0x40})),
            can::SendStatus::ok);
  drives->poll(can::Duration{0});
  EXPECT_TRUE(drives->feedback()[can::Wheel::left].has_odometry);
}
