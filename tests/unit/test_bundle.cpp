#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "nav/map/build.hpp"
#include "nav/map/bundle.hpp"
#include "nav/map/digest.hpp"
#include "nav/map/load.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace nav;

namespace {

// A scratch directory per test, removed afterwards.
class BundleTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_ = std::make_unique<test::ScratchDir>(
        "tablenav-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    root_ = scratch_->path();
    map_path_ = root_ / "eurobot.yaml";
    fs::copy_file(test::source_path("maps/eurobot.yaml"), map_path_);
  }
  void TearDown() override { scratch_.reset(); }

  map::Bundle build(const fs::path& map_path) {
    const map::Map m = map::load_map_file(map_path.string());
    return map::build_bundle(m, map_path.string(), test::read_file(map_path));
  }
  fs::path write_fresh(const std::string& name) {
    const fs::path dir = root_ / name;
    map::write_bundle(build(map_path_), dir.string());
    return dir;
  }
  std::string error_of(const fs::path& dir) {
    try {
      map::read_bundle(dir.string());
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  }

  std::unique_ptr<test::ScratchDir> scratch_;
  fs::path root_;
  fs::path map_path_;
};

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(geometry::Vec2 a, geometry::Vec2 b) {
  return same_bits(a.x, b.x) && same_bits(a.y, b.y);
}
bool same_bits(const geometry::Polygon& a, const geometry::Polygon& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!same_bits(a[i], b[i])) return false;
  }
  return true;
}

}  // namespace

TEST_F(BundleTest, RoundTripIsBitExact) {
  const map::Bundle original = build(map_path_);
  const fs::path dir = root_ / "b";
  map::write_bundle(original, dir.string());
  const map::Bundle loaded = map::read_bundle(dir.string());

  EXPECT_EQ(loaded.source_map_sha256, map::sha256_hex(test::read_file(map_path_)));
  ASSERT_EQ(loaded.obstacles.size(), original.obstacles.size());
  for (std::size_t i = 0; i < original.obstacles.size(); ++i) {
    EXPECT_EQ(loaded.obstacles[i].name, original.obstacles[i].name);
    EXPECT_TRUE(same_bits(loaded.obstacles[i].polygon, original.obstacles[i].polygon));
    ASSERT_EQ(loaded.obstacles[i].pieces.size(), original.obstacles[i].pieces.size());
    for (std::size_t k = 0; k < original.obstacles[i].pieces.size(); ++k) {
      EXPECT_TRUE(same_bits(loaded.obstacles[i].pieces[k], original.obstacles[i].pieces[k]));
    }
  }
  ASSERT_EQ(loaded.shapes.size(), original.shapes.size());
  std::size_t elements = 0;
  for (std::size_t s = 0; s < original.shapes.size(); ++s) {
    const auto& a = original.shapes[s];
    const auto& b = loaded.shapes[s];
    EXPECT_TRUE(same_bits(a.radius_mm, b.radius_mm));
    ASSERT_EQ(a.pieces.size(), b.pieces.size());
    for (std::size_t p = 0; p < a.pieces.size(); ++p) {
      const auto& ea = a.pieces[p].expanded;
      const auto& eb = b.pieces[p].expanded;
      EXPECT_TRUE(same_bits(ea.circumscribed, eb.circumscribed));
      EXPECT_TRUE(same_bits(ea.box.min, eb.box.min) && same_bits(ea.box.max, eb.box.max));
      ASSERT_EQ(ea.elements.size(), eb.elements.size());
      for (std::size_t k = 0; k < ea.elements.size(); ++k) {
        const auto& x = ea.elements[k];
        const auto& y = eb.elements[k];
        EXPECT_EQ(x.kind, y.kind);
        EXPECT_EQ(x.source, y.source);
        EXPECT_TRUE(same_bits(x.a, y.a) && same_bits(x.b, y.b) && same_bits(x.normal, y.normal) &&
                    same_bits(x.radius_mm, y.radius_mm));
        if (x.kind == geometry::ExpandedElement::Kind::arc) {
          EXPECT_TRUE(same_bits(x.center, y.center) && same_bits(x.sweep_rad, y.sweep_rad) &&
                      same_bits(x.start_angle_rad, y.start_angle_rad));
        }
        ++elements;
      }
    }
  }
  EXPECT_GT(elements, 100u);
  // Writing what was read gives the same bytes: nothing is lost or re-rounded.
  const fs::path again = root_ / "again";
  map::write_bundle(loaded, again.string());
  for (const char* f : {"manifest.json", "map.json", "geometry.json"}) {
    EXPECT_EQ(test::read_file(dir / f), test::read_file(again / f)) << f;
  }
}

TEST_F(BundleTest, BuildIsDeterministic) {
  const fs::path a = write_fresh("a");
  const fs::path b = write_fresh("b");
  EXPECT_EQ(test::read_file(a / "geometry.json"), test::read_file(b / "geometry.json"));
}

TEST_F(BundleTest, BordersAndShapesArePresent) {
  const map::Bundle b = build(map_path_);
  int borders = 0;
  for (const auto& o : b.obstacles) borders += o.border;
  EXPECT_EQ(borders, 4);
  ASSERT_NE(b.find_shape("arm_open"), nullptr);
  EXPECT_GT(b.find_shape("arm_open")->radius_mm, b.find_shape("default")->radius_mm);
}

// ---- the map's symmetry (optional in map.json)

namespace {
// Replaces map.json and fixes its size and digest in the manifest (a hand-edited bundle).
void rewrite_map_json(const fs::path& dir, const nlohmann::json& map_json) {
  const std::string bytes = map_json.dump();
  test::write_file(dir / "map.json", bytes);
  auto m = nlohmann::json::parse(test::read_file(dir / "manifest.json"));
  for (auto& f : m["files"]) {
    if (f["path"] == "map.json") {
      f["bytes"] = bytes.size();
      f["sha256"] = map::sha256_hex(bytes);
    }
  }
  test::write_file(dir / "manifest.json", m.dump(2));
}
}  // namespace

TEST_F(BundleTest, SymmetryRoundTrip) {
  const map::Bundle original = build(map_path_);
  ASSERT_TRUE(original.map.symmetry.has_value()) << "maps/eurobot.yaml declares one";
  const fs::path dir = root_ / "b";
  map::write_bundle(original, dir.string());
  const map::Bundle loaded = map::read_bundle(dir.string());
  ASSERT_TRUE(loaded.map.symmetry.has_value());
  EXPECT_EQ(loaded.map.symmetry->axis, map::SymmetryAxis::x);
  EXPECT_TRUE(same_bits(loaded.map.symmetry->at_mm, 1500.0));
  EXPECT_EQ(loaded.map.symmetry->one_sided, original.map.symmetry->one_sided);
  EXPECT_EQ(
      nlohmann::json::parse(test::read_file(dir / "map.json"))["symmetry"],
      (nlohmann::json{{"axis", "x"},
                      {"at_mm", 1500.0},
                      {"one_sided", {"crate_a", "crate_b", "dock_corner", "ledge", "buoy"}}}));

  // An axis-y symmetry with no one-sided obstacle comes back as well.
  map::Bundle y = original;
  y.map.symmetry = map::Symmetry{map::SymmetryAxis::y, 987.625, {}};
  map::write_bundle(y, (root_ / "y").string());
  const map::Bundle y_loaded = map::read_bundle((root_ / "y").string());
  ASSERT_TRUE(y_loaded.map.symmetry.has_value());
  EXPECT_EQ(y_loaded.map.symmetry->axis, map::SymmetryAxis::y);
  EXPECT_TRUE(same_bits(y_loaded.map.symmetry->at_mm, 987.625));
  EXPECT_TRUE(y_loaded.map.symmetry->one_sided.empty());
}

TEST_F(BundleTest, WithoutSymmetry) {
  // A map without the key gives a map.json without it: bundles built before symmetry existed
  // are the same bytes, and they load with no symmetry.
  map::Bundle plain = build(map_path_);
  plain.map.symmetry.reset();
  const fs::path dir = root_ / "plain";
  map::write_bundle(plain, dir.string());
  const std::string map_json = test::read_file(dir / "map.json");
  EXPECT_EQ(map_json.find("symmetry"), std::string::npos);
  EXPECT_FALSE(map::read_bundle(dir.string()).map.symmetry.has_value());
  // And the symmetric bundle's map.json differs from it by exactly that key.
  const fs::path sym = write_fresh("sym");
  auto j = nlohmann::json::parse(test::read_file(sym / "map.json"));
  j.erase("symmetry");
  EXPECT_EQ(j, nlohmann::json::parse(map_json));
}

TEST_F(BundleTest, MalformedSymmetry) {
  const fs::path dir = write_fresh("b");
  const auto original = nlohmann::json::parse(test::read_file(dir / "map.json"));
  const auto error_with = [&](const char* key, const nlohmann::json& value) {
    auto j = original;
    j["symmetry"][key] = value;
    rewrite_map_json(dir, j);
    return error_of(dir);
  };
  const std::string prefix = (dir / "map.json").string() + ": error: malformed (";
  for (const auto& [key, value] :
       std::vector<std::pair<const char*, nlohmann::json>>{{"axis", "z"},
                                                           {"axis", 1},
                                                           {"at_mm", 3000.0},
                                                           {"at_mm", -1.0},
                                                           {"at_mm", "1500"},
                                                           {"one_sided", {"nowhere"}},
                                                           {"one_sided", 3}}) {
    const std::string e = error_with(key, value);
    EXPECT_EQ(e.rfind(prefix, 0), 0u) << key << " = " << value.dump() << ": " << e;
  }
  // Put back as written, it loads again.
  rewrite_map_json(dir, original);
  EXPECT_EQ(error_of(dir), "");
}

// ---- corrupted bundles: each with the exact message it must give.

TEST_F(BundleTest, MissingManifest) {
  const fs::path dir = write_fresh("b");
  fs::remove(dir / "manifest.json");
  EXPECT_EQ(error_of(dir), (dir / "manifest.json").string() +
                               ": error: missing: this is not a bundle built by nav-map build");
}

TEST_F(BundleTest, NotADirectory) {
  EXPECT_EQ(error_of(root_ / "nothing"),
            (root_ / "nothing").string() +
                ": error: not a bundle directory (build one with nav-map build MAP -o DIR)");
}

TEST_F(BundleTest, TruncatedManifest) {
  const fs::path dir = write_fresh("b");
  const std::string m = test::read_file(dir / "manifest.json");
  test::write_file(dir / "manifest.json", m.substr(0, m.size() / 2));
  const std::string e = error_of(dir);
  EXPECT_EQ(e.rfind((dir / "manifest.json").string() + ": error: not valid JSON at byte ", 0), 0u)
      << e;
  EXPECT_NE(e.find("truncated or altered; rebuild it with nav-map build"), std::string::npos) << e;
}

TEST_F(BundleTest, OtherFormatVersion) {
  const fs::path dir = write_fresh("b");
  auto m = nlohmann::json::parse(test::read_file(dir / "manifest.json"));
  m["format"] = "tablenav-bundle/0";
  test::write_file(dir / "manifest.json", m.dump(2));
  EXPECT_EQ(error_of(dir), (dir / "manifest.json").string() +
                               ": error: bundle format 'tablenav-bundle/0' is not supported: this "
                               "tool reads 'tablenav-bundle/1'; rebuild it with nav-map build");
}

TEST_F(BundleTest, TruncatedGeometry) {
  const fs::path dir = write_fresh("b");
  const std::string g = test::read_file(dir / "geometry.json");
  test::write_file(dir / "geometry.json", g.substr(0, 100));
  EXPECT_EQ(error_of(dir), (dir / "geometry.json").string() +
                               ": error: 100 bytes where the manifest says " +
                               std::to_string(g.size()) +
                               ": the file is truncated or altered; rebuild it with nav-map build");
}

TEST_F(BundleTest, AlteredGeometry) {
  const fs::path dir = write_fresh("b");
  std::string g = test::read_file(dir / "geometry.json");
  const std::size_t digit = g.find_first_of("123456789", g.size() / 2);
  g[digit] = g[digit] == '9' ? '8' : static_cast<char>(g[digit] + 1);
  test::write_file(dir / "geometry.json", g);
  EXPECT_EQ(error_of(dir), (dir / "geometry.json").string() +
                               ": error: SHA-256 differs from the manifest: the file was altered; "
                               "rebuild it with nav-map build");
}

TEST_F(BundleTest, MissingListedFile) {
  const fs::path dir = write_fresh("b");
  fs::remove(dir / "map.json");
  EXPECT_EQ(error_of(dir),
            (dir / "map.json").string() +
                ": error: missing (the manifest lists it); rebuild it with nav-map build");
}

TEST_F(BundleTest, SourceMapChanged) {
  const fs::path dir = write_fresh("b");
  test::write_file(map_path_, test::read_file(map_path_) + "# edited\n");
  const std::string e = error_of(dir);
  EXPECT_EQ(e.rfind(dir.string() + ": error: the map " + map_path_.string() +
                        " changed since this bundle was built from it (SHA-256 ",
                    0),
            0u)
      << e;
  // On the robot the source map is usually absent: then the bundle is accepted.
  fs::remove(map_path_);
  EXPECT_EQ(error_of(dir), "");
}

TEST_F(BundleTest, ManifestPointingOutside) {
  const fs::path dir = write_fresh("b");
  auto m = nlohmann::json::parse(test::read_file(dir / "manifest.json"));
  m["files"][0]["path"] = "../../etc/passwd";
  test::write_file(dir / "manifest.json", m.dump(2));
  EXPECT_EQ(error_of(dir), (dir / "manifest.json").string() +
                               ": error: lists a file outside the bundle: '../../etc/passwd'");
}

TEST_F(BundleTest, MalformedContentWithValidChecksum) {
  // A hand-edited bundle whose manifest was updated to match: the structure check still holds.
  const fs::path dir = write_fresh("b");
  const std::string g = "{\"obstacles\": 3}\n";
  test::write_file(dir / "geometry.json", g);
  auto m = nlohmann::json::parse(test::read_file(dir / "manifest.json"));
  for (auto& f : m["files"]) {
    if (f["path"] == "geometry.json") {
      f["bytes"] = g.size();
      f["sha256"] = map::sha256_hex(g);
    }
  }
  test::write_file(dir / "manifest.json", m.dump(2));
  const std::string e = error_of(dir);
  EXPECT_EQ(e.rfind((dir / "geometry.json").string() + ": error: malformed (", 0), 0u) << e;
}

// ---- atomic writes

namespace {
void crash_after_geometry(const std::string& file) {
  if (file == "geometry.json") throw Error("simulated crash");
}
}  // namespace

TEST_F(BundleTest, FailedWriteLeavesThePreviousBundle) {
  const fs::path dir = write_fresh("b");
  const std::string before = test::read_file(dir / "manifest.json");
  map::Bundle changed = build(map_path_);
  changed.map.name = "changed";
  map::BundleWriteOptions crash;
  crash.after_file = crash_after_geometry;
  EXPECT_THROW(map::write_bundle(changed, dir.string(), crash), Error);
  EXPECT_EQ(test::read_file(dir / "manifest.json"), before);
  EXPECT_EQ(error_of(dir), "");
  // No temporary directory is left behind.
  for (const auto& e : fs::directory_iterator(root_)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  }
  // And a successful rebuild replaces it.
  map::write_bundle(changed, dir.string());
  EXPECT_EQ(map::read_bundle(dir.string()).map.name, "changed");
}

TEST_F(BundleTest, RefusesToReplaceADirectoryThatIsNotABundle) {
  const fs::path dir = root_ / "precious";
  fs::create_directories(dir);
  test::write_file(dir / "notes.txt", "keep me");
  try {
    map::write_bundle(build(map_path_), dir.string());
    FAIL() << "should refuse";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              dir.string() +
                  ": error: refusing to replace it: it exists and is not a tablenav "
                  "bundle (no manifest.json)");
  }
  EXPECT_EQ(test::read_file(dir / "notes.txt"), "keep me");
}
