// The closed-loop scenario suite: every run of tests/scenarios/scenarios.yaml through nav-run's
// own entry point (--bus sim), then an independent contact check of the logged true poses:
// exact polygon intersection (exact orientation predicates) of the true robot outline against
// every obstacle polygon of the map and the table's edges — not the controller's collision code.
// (tests/support/true_contact.hpp, shared with the soak and the fault-injection tests.)
// Prints a table: scenario, outcome, time to goal, path length / shortest, minimum clearance.

#include <unistd.h>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "nav/cli/nav_map.hpp"
#include "nav/cli/nav_run.hpp"
#include "nav/map/load.hpp"
#include "test_support.hpp"
#include "true_contact.hpp"

namespace fs = std::filesystem;

namespace {

struct Row {
  std::string name, outcome;
  bool ok = false;
  double time_s = NAN, path_mm = NAN, ratio = NAN, clearance_mm = NAN, final_error_mm = NAN;
  int contacts = 0, poses = 0;
};

}  // namespace

TEST(Scenarios, EveryRunEndsAsExpectedWithoutContact) {
  fs::current_path(NAV_SOURCE_DIR);
  const YAML::Node suite = YAML::LoadFile("tests/scenarios/scenarios.yaml");
  const fs::path work =
      fs::path(::testing::TempDir()) / ("tablenav-scenarios-" + std::to_string(::getpid()));
  fs::remove_all(work);
  fs::create_directories(work);

  std::map<std::string, std::string> bundles;  // map -> bundle dir
  std::map<std::string, nav::map::Map> maps;
  std::vector<Row> rows;
  const auto noisy = suite["defaults"]["noisy"];
  for (const YAML::Node& s : suite["scenarios"]) {
    Row row;
    row.name = s["name"].as<std::string>();
    SCOPED_TRACE(row.name);
    std::string map_name = s["map"].as<std::string>();
    const std::string map_file =
        map_name.find('/') == std::string::npos ? "maps/" + map_name + ".yaml" : map_name + ".yaml";
    if (bundles.count(map_file) == 0) {
      const std::string dir = (work / fs::path(map_file).stem()).string();
      std::ostringstream out, err;
      const char* argv[] = {"nav-map", "build", map_file.c_str(), "-o", dir.c_str()};
      ASSERT_EQ(nav::cli::nav_map_main(5, argv, out, err), 0) << err.str();
      bundles[map_file] = dir;
      maps[map_file] = nav::map::load_map_file(map_file);
    }
    const std::string log = (work / (row.name + ".csv")).string();
    std::vector<std::string> args{"nav-run", bundles[map_file], "--bus", "sim", "--log", log};
    for (const YAML::Node& a : s["args"]) args.push_back(a.as<std::string>());
    if (s["noisy"] && s["noisy"].as<bool>()) {
      for (const YAML::Node& a : noisy) args.push_back(a.as<std::string>());
    }
    std::vector<const char*> argv;
    for (const std::string& a : args) argv.push_back(a.c_str());
    if (s["known_issue"]) {
      // Run and shown, not judged: the open problem it records (docs/testing.md).
      std::ostringstream out, err;
      const int rc = nav::cli::nav_run_main(static_cast<int>(argv.size()), argv.data(), out, err);
      row.outcome = "KNOWN:" + out.str().substr(0, out.str().find(':')) +
                    err.str().substr(0, err.str().find(':'));
      std::printf("known issue %s (exit %d): %s\n", row.name.c_str(), rc,
                  s["known_issue"].as<std::string>().c_str());
      row.ok = true;
      rows.push_back(row);
      continue;
    }
    std::ostringstream out, err;
    const int rc = nav::cli::nav_run_main(static_cast<int>(argv.size()), argv.data(), out, err);
    const std::string said = out.str() + err.str();
    const bool expect_reached = !s["expect"] || s["expect"].as<std::string>() == "reached";
    if (expect_reached) {
      EXPECT_EQ(rc, 0) << said;
    } else {
      EXPECT_EQ(rc, 1) << said;
      EXPECT_NE(said.find(s["message"].as<std::string>()), std::string::npos) << said;
    }
    row.outcome = said.substr(0, said.find(':'));
    // "…| time T s | path P mm (R x shortest S mm) | min clearance C mm |…"
    const auto number_after = [&](const char* key) {
      const std::size_t at = said.find(key);
      return at == std::string::npos ? NAN : std::atof(said.c_str() + at + std::strlen(key));
    };
    row.time_s = number_after("time ");
    row.path_mm = number_after("path ");
    row.ratio = number_after("mm (");
    row.clearance_mm = number_after("min clearance ");
    ASSERT_TRUE(fs::exists(log)) << "no log written: " << said;
    std::ifstream log_in(log);
    const nav::test::ContactSummary contacts =
        nav::test::check_log_contacts(maps[map_file], log_in);
    row.contacts = contacts.contacts;
    row.poses = contacts.poses;
    EXPECT_EQ(row.contacts, 0) << row.contacts << " logged poses touch something, first "
                               << contacts.first_what << " at t " << contacts.first_t_s << " s";
    EXPECT_GT(row.poses, 0);
    // arrive: [x, y, within_mm]: the true final position (the last logged row) near the goal.
    bool arrived = true;
    if (s["arrive"]) {
      const auto a = s["arrive"].as<std::vector<double>>();
      std::ifstream again(log);
      const std::string text((std::istreambuf_iterator<char>(again)),
                             std::istreambuf_iterator<char>());
      const auto rows_read = nav::trajectory::parse_csv(text, log).rows;
      const nav::geometry::Vec2 end = rows_read.back().pose.position();
      row.final_error_mm = std::hypot(end.x - a.at(0), end.y - a.at(1));
      arrived = row.final_error_mm <= a.at(2);
      EXPECT_LE(row.final_error_mm, a.at(2)) << "true final position " << end.x << ", " << end.y;
    }
    row.ok = (expect_reached ? rc == 0 : rc == 1) && row.contacts == 0 && arrived;
    rows.push_back(row);
  }

  std::printf("\n%-32s %-10s %9s %10s %8s %12s %9s %9s\n", "scenario", "outcome", "time_s",
              "path_mm", "/short", "clearance_mm", "contacts", "final_mm");
  int passed = 0;
  for (const Row& r : rows) {
    std::printf("%-32s %-10s %9.2f %10.0f %8.2f %12.1f %9d %9.1f%s\n", r.name.c_str(),
                r.outcome.c_str(), r.time_s, r.path_mm, r.ratio, r.clearance_mm, r.contacts,
                r.final_error_mm, r.ok ? "" : "  <-- FAILED");
    passed += r.ok;
  }
  std::printf("%d of %zu scenarios as expected\n", passed, rows.size());
  EXPECT_GE(rows.size(), 45u);
}
