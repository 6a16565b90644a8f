// Planning artefacts in the bundle (graph-<shape>.json, nf-<goal>-<shape>.npy): round trip,
// corruption checks, and the nav-map path / export-ros commands over a freshly built bundle.

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "nav/cli/nav_map.hpp"
#include "nav/map/build.hpp"
#include "nav/map/bundle.hpp"
#include "nav/map/digest.hpp"
#include "nav/map/load.hpp"
#include "nav/planning/planning.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace nav;

namespace {

class PlanningBundle : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_ = std::make_unique<test::ScratchDir>(
        "tablenav-planning-" +
        std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    root_ = scratch_->path();
    map_path_ = root_ / "eurobot.yaml";
    fs::copy_file(test::source_path("maps/eurobot.yaml"), map_path_);
    dir_ = root_ / "bundle";
    const map::Map m = map::load_map_file(map_path_.string());
    map::Bundle b = map::build_bundle(m, map_path_.string(), test::read_file(map_path_));
    planning::PlanningBuildOptions o;
    o.resolution_mm = 20;
    planning::add_planning_artefacts(b, o);
    map::write_bundle(b, dir_.string());
  }
  void TearDown() override { scratch_.reset(); }

  std::string error_of() {
    try {
      map::read_bundle(dir_.string());
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  }
  // Rewrites a file and its manifest entry so that only the content checks can catch it.
  void replace_with_valid_digest(const std::string& name, const std::string& bytes) {
    test::write_file(dir_ / name, bytes);
    nlohmann::json manifest = nlohmann::json::parse(test::read_file(dir_ / "manifest.json"));
    for (auto& f : manifest["files"]) {
      if (f["path"] == name) {
        f["bytes"] = bytes.size();
        f["sha256"] = map::sha256_hex(bytes);
      }
    }
    test::write_file(dir_ / "manifest.json", manifest.dump(2));
  }
  int cli(std::vector<std::string> args, std::string& out, std::string& err) {
    args.insert(args.begin(), "nav-map");
    std::vector<const char*> argv;
    for (const auto& a : args) argv.push_back(a.c_str());
    std::ostringstream o, e;
    const int rc = cli::nav_map_main(static_cast<int>(argv.size()), argv.data(), o, e);
    out = o.str();
    err = e.str();
    return rc;
  }

  std::unique_ptr<test::ScratchDir> scratch_;
  fs::path root_, map_path_, dir_;
};

TEST_F(PlanningBundle, RoundTripKeepsGraphsAndGridsBitExact) {
  const map::Bundle b = map::read_bundle(dir_.string());
  ASSERT_EQ(b.graphs.size(), 2u);
  ASSERT_EQ(b.nav_grids.size(), b.map.goals.size() * 2);
  const map::NavGrid* g = b.find_nav_grid("target", "default");
  ASSERT_NE(g, nullptr);
  EXPECT_EQ(g->width, 150);
  EXPECT_EQ(g->height, 100);
  EXPECT_EQ(g->resolution_mm, 20);
  EXPECT_NEAR(g->clearance_mm, b.find_shape("default")->radius_mm, 1e-12);
  // At the goal the NF is about 0 and grows away from it.
  EXPECT_LT(planning::nav_value(*g, b.map.find_goal("target")->pose.position()), 20.0);
  EXPECT_GT(planning::nav_value(*g, {400, 500}), 2000.0);
  // The stored graph is the one a fresh build gives.
  const auto loaded = planning::load_tangent_graph(b, "default");
  const auto fresh =
      planning::build_tangent_graph(planning::circumscribed_polygons(*b.find_shape("default")));
  EXPECT_EQ(loaded.edges, fresh.edges);
  const fs::path again = root_ / "again";
  map::write_bundle(b, again.string());
  for (const auto& e : fs::directory_iterator(dir_)) {
    EXPECT_EQ(test::read_file(e.path()), test::read_file(again / e.path().filename()))
        << e.path().filename();
  }
  const std::string npy = test::read_file(dir_ / "nf-target-default.npy");
  EXPECT_EQ(npy.substr(0, 6), "\x93NUMPY");
  EXPECT_NE(npy.find("'descr': '<f4', 'fortran_order': False, 'shape': (100, 150)"),
            std::string::npos);
  const auto manifest = nlohmann::json::parse(test::read_file(dir_ / "manifest.json"));
  bool found = false;
  for (const auto& m : manifest["nav_grids"]) {
    if (m["path"] == "nf-target-default.npy") {
      found = true;
      EXPECT_EQ(m["size"], nlohmann::json::array({150, 100}));
      EXPECT_EQ(m["goal"], "target");
      EXPECT_EQ(m["shape"], "default");
    }
  }
  EXPECT_TRUE(found);
}

TEST_F(PlanningBundle, TruncatedNpy) {
  const std::string bytes = test::read_file(dir_ / "nf-target-default.npy");
  test::write_file(dir_ / "nf-target-default.npy", bytes.substr(0, bytes.size() / 2));
  EXPECT_NE(error_of().find("nf-target-default.npy: error: " + std::to_string(bytes.size() / 2) +
                            " bytes where the manifest says " + std::to_string(bytes.size()) +
                            ": the file is truncated or altered"),
            std::string::npos)
      << error_of();
}

TEST_F(PlanningBundle, AlteredNpy) {
  std::string bytes = test::read_file(dir_ / "nf-start-arm_open.npy");
  bytes[bytes.size() - 3] ^= 0x40;
  test::write_file(dir_ / "nf-start-arm_open.npy", bytes);
  EXPECT_NE(error_of().find("nf-start-arm_open.npy: error: SHA-256 differs from the manifest"),
            std::string::npos)
      << error_of();
}

TEST_F(PlanningBundle, NpyWithAnotherShapeAndValidDigest) {
  std::string bytes = test::read_file(dir_ / "nf-target-default.npy");
  const auto at = bytes.find("(100, 150)");
  ASSERT_NE(at, std::string::npos);
  bytes.replace(at, 10, "(150, 100)");
  replace_with_valid_digest("nf-target-default.npy", bytes);
  EXPECT_NE(error_of().find("nf-target-default.npy: error: shape (150, 100) where the manifest "
                            "says (100, 150); rebuild it with nav-map build"),
            std::string::npos)
      << error_of();
}

TEST_F(PlanningBundle, NpyWithAnotherDtypeAndValidDigest) {
  std::string bytes = test::read_file(dir_ / "nf-target-default.npy");
  bytes.replace(bytes.find("<f4"), 3, "<f8");
  replace_with_valid_digest("nf-target-default.npy", bytes);
  EXPECT_NE(error_of().find("dtype '<f8' where '<f4' (float32) is expected"), std::string::npos)
      << error_of();
}

TEST_F(PlanningBundle, GraphWithAMissingNodeAndValidDigest) {
  nlohmann::json g = nlohmann::json::parse(test::read_file(dir_ / "graph-default.json"));
  g["edges"].push_back({0, 100000});
  replace_with_valid_digest("graph-default.json", g.dump());
  EXPECT_NE(error_of().find("graph-default.json: error: malformed ("), std::string::npos)
      << error_of();
}

TEST_F(PlanningBundle, ManifestNamingAnUnlistedGrid) {
  nlohmann::json manifest = nlohmann::json::parse(test::read_file(dir_ / "manifest.json"));
  manifest["nav_grids"][0]["path"] = "nf-nowhere-default.npy";
  test::write_file(dir_ / "manifest.json", manifest.dump(2));
  EXPECT_NE(error_of().find("names 'nf-nowhere-default.npy' but does not list it in files"),
            std::string::npos)
      << error_of();
}

TEST_F(PlanningBundle, PathCommand) {
  std::string out, err;
  EXPECT_EQ(
      cli({"path", dir_.string(), "--from", "400,500", "--to", "2600,500", "--json"}, out, err), 0)
      << err;
  const auto doc = nlohmann::json::parse(out);
  EXPECT_EQ(doc["status"], "found");
  EXPECT_NEAR(doc["length_mm"].get<double>(), 2213.2, 0.1);
  EXPECT_EQ(doc["waypoints"].front(), nlohmann::json::array({400.0, 500.0}));
  EXPECT_EQ(doc["waypoints"].back(), nlohmann::json::array({2600.0, 500.0}));

  EXPECT_EQ(cli({"path", dir_.string(), "--from", "400,500", "--to", "2600,500"}, out, err), 0);
  EXPECT_EQ(out.substr(0, 38), "path (default): 2213.2 mm, 8 waypoints") << out;

  // 5 mm below the stage, inside the circumcircle clearance, where the outline fits (backed
  // up to it): left by the nearest boundary point.
  EXPECT_EQ(cli({"path", dir_.string(), "--from", "1500,1445", "--to", "400,500"}, out, err), 0)
      << err;
  EXPECT_NE(out.find("the start lies inside the circumcircle clearance: leaving it first"),
            std::string::npos)
      << out;

  // For the wider arm_open shape the pocket below the stage is closed off by the pillars and the
  // totem: no path is a status (exit 1), not an error.
  EXPECT_EQ(cli({"path", dir_.string(), "--from", "1500,1445", "--to", "400,500", "--shape",
                 "arm_open", "--json"},
                out, err),
            1);
  EXPECT_EQ(out, "{\"length_mm\":null,\"status\":\"no_path\",\"waypoints\":[]}\n");
  EXPECT_EQ(err, "");

  EXPECT_EQ(cli({"path", dir_.string(), "--from", "400;500", "--to", "1,1"}, out, err), 2);
  EXPECT_NE(err.find("--from '400;500': expected X,Y (mm)"), std::string::npos) << err;
  EXPECT_EQ(
      cli({"path", dir_.string(), "--from", "1,1", "--to", "2,2", "--shape", "wide"}, out, err), 2);
  EXPECT_NE(err.find("no robot shape 'wide' (it has default, arm_open)"), std::string::npos) << err;
}

// Issue #17: a start or goal the outline fits at no heading is refused (exit 2), naming the
// obstacle; a goal only the exact outline reaches is a docking goal, and its path is printed.
TEST_F(PlanningBundle, PathRefusesPosesTheOutlineCannotOccupy) {
  std::string out, err;
  EXPECT_EQ(cli({"path", dir_.string(), "--from", "400,500", "--to", "1500,900"}, out, err), 2);
  EXPECT_EQ(out, "");
  EXPECT_EQ(err,
            "nav-map: error: goal (1500, 900): the outline of shape 'default', grown by the 10 mm "
            "safety margin, overlaps obstacle 'totem' at every heading, anywhere within the 20 mm "
            "goal tolerance\n");
  // 15 mm above the totem's edge.
  EXPECT_EQ(cli({"path", dir_.string(), "--from", "400,500", "--to", "1500,1040"}, out, err), 2);
  EXPECT_NE(err.find("goal (1500, 1040): the outline of shape 'default', grown by the 10 mm "
                     "safety margin, overlaps obstacle 'totem' at every heading"),
            std::string::npos)
      << err;
  // Without the margin it fits no better: the fulcrum is 100 mm from the outline's sides, 35 mm
  // from the totem.
  EXPECT_EQ(cli({"path", dir_.string(), "--from", "400,500", "--to", "1500,1040",
                 "--safety-margin-mm", "0", "--json"},
                out, err),
            2);
  EXPECT_NE(err.find("goal (1500, 1040): the outline of shape 'default' overlaps obstacle "
                     "'totem' at every heading"),
            std::string::npos)
      << err;
  EXPECT_EQ(cli({"path", dir_.string(), "--from", "1500,900", "--to", "400,500"}, out, err), 2);
  EXPECT_EQ(err,
            "nav-map: error: start (1500, 900): the outline of shape 'default', shrunk by the 10 "
            "mm safety margin, overlaps obstacle 'totem' at every heading\n");
  EXPECT_EQ(cli({"path", dir_.string(), "--from", "400,500", "--to", "3100,500"}, out, err), 2);
  EXPECT_EQ(err, "nav-map: error: goal (3100, 500): is outside the table (3000 x 2000 mm)\n");

  // 20 mm above the ledge: the grown outline fits with its back to it only.
  EXPECT_EQ(cli({"path", dir_.string(), "--from", "400,500", "--to", "2650,1210"}, out, err), 0)
      << err;
  EXPECT_NE(out.find("the goal lies inside the circumcircle clearance: docking needed"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("the outline fits at the goal only at some headings: nav-run ends at "),
            std::string::npos)
      << out;
  EXPECT_EQ(out.find("entering it last"), std::string::npos) << out;
}

TEST_F(PlanningBundle, ExportRos) {
  std::string out, err;
  const fs::path ros = root_ / "ros";
  ASSERT_EQ(cli({"export-ros", dir_.string(), "--goal", "target", "-o", ros.string()}, out, err), 0)
      << err;
  const std::string yaml = test::read_file(ros / "nf-target-default.yaml");
  EXPECT_NE(yaml.find("image: nf-target-default.pgm"), std::string::npos);
  EXPECT_NE(yaml.find("resolution: 0.02"), std::string::npos);
  EXPECT_NE(yaml.find("mode: scale"), std::string::npos);
  const std::string pgm = test::read_file(ros / "occupancy.pgm");
  EXPECT_EQ(pgm.substr(0, 2), "P5");
  const auto header_end = pgm.find("255\n");
  ASSERT_NE(header_end, std::string::npos);
  EXPECT_EQ(pgm.size() - header_end - 4, 150u * 100u);
  EXPECT_NE(pgm.find("150 100\n"), std::string::npos);
  EXPECT_EQ(cli({"export-ros", dir_.string(), "--goal", "nowhere", "-o", ros.string()}, out, err),
            2);
  EXPECT_NE(err.find("no NF grid for goal 'nowhere' and shape 'default'"), std::string::npos)
      << err;
}

}  // namespace
