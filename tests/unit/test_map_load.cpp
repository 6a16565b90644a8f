#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "nav/map/load.hpp"
#include "test_support.hpp"

using namespace nav;

namespace {

const char* kGood = R"(format: tablenav-map/1
name: t
table: {width_mm: 3000, height_mm: 2000}
robot:
  wheel_base_mm: 280
  max_wheel_speed_mm_s: 400
  max_wheel_accel_mm_s2: 1000
  cycle_s: 0.05
  shapes:
    default: [[-100, 150], [150, 150], [150, -150], [-100, -150]]
obstacles:
  - {name: rock, polygon: [[1000, 900], [1400, 900], [1400, 600], [1000, 600]]}
  - {name: totem, circle: {center: [1500, 1000], radius_mm: 125}}
goals:
  start: [250, 250, 90]
)";

std::string error_of(const std::string& text) {
  try {
    map::load_map_string(text, "m.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(MapLoad, NormalisesOrientationAndUnits) {
  const map::Map m = map::load_map_string(kGood, "m.yaml");
  ASSERT_EQ(m.obstacles.size(), 2u);
  EXPECT_GT(geometry::signed_area(m.obstacles[0].polygon), 0.0) << "clockwise input made ccw";
  EXPECT_GT(geometry::signed_area(m.robot.shapes[0].polygon), 0.0);
  EXPECT_NEAR(m.goals[0].pose.theta_rad, std::numbers::pi / 2, 1e-15);
  EXPECT_EQ(m.obstacles[0].where.line, 12);
}

TEST(MapLoad, CircleBecomesCircumscribedPolygonWithin1mm) {
  const map::Map m = map::load_map_string(kGood, "m.yaml");
  const map::Obstacle& totem = m.obstacles[1];
  ASSERT_TRUE(totem.circle.has_value());
  const int n = totem.circle->sides;
  EXPECT_EQ(static_cast<int>(totem.polygon.size()), n);
  const double overshoot = 125.0 / std::cos(std::numbers::pi / n) - 125.0;
  EXPECT_LE(overshoot, 1.0);
  // One side fewer would overshoot by more than 1 mm: the count is the smallest that fits.
  EXPECT_GT(125.0 / std::cos(std::numbers::pi / (n - 1)) - 125.0, 1.0);
  // Every edge is tangent to the circle: its midpoint is at the radius.
  for (std::size_t i = 0; i < totem.polygon.size(); ++i) {
    const geometry::Vec2 mid = (totem.polygon[i] + totem.polygon[(i + 1) % n]) * 0.5;
    EXPECT_NEAR(geometry::distance(mid, {1500, 1000}), 125.0, 1e-9);
  }
}

TEST(MapLoad, CircumradiusAboutTheFulcrum) {
  const map::Map m = map::load_map_string(kGood, "m.yaml");
  EXPECT_NEAR(m.robot.shapes[0].circumradius_mm(), std::hypot(150.0, 150.0), 1e-12);
}

TEST(MapLoad, ObstacleMayTouchTheTableEdgeAndOtherObstacles) {
  std::string text = kGood;
  text.replace(text.find("[[1000, 900]"),
               std::string("[[1000, 900], [1400, 900], [1400, 600], [1000, 600]]").size(),
               "[[0, 500], [1375, 500], [1375, 1000], [0, 1000]]");
  text += "  end: [2900, 1900, 0]\n";
  EXPECT_EQ(error_of(text), "");
}

TEST(MapLoad, NumbersAreParsedStrictly) {
  std::string text = kGood;
  text.replace(text.find("280"), 3, "280mm");
  EXPECT_EQ(error_of(text),
            "m.yaml:5:18: error: robot.wheel_base_mm must be a number, got '280mm'");
  text = kGood;
  text.replace(text.find("280"), 3, "+2.8e2");
  EXPECT_EQ(error_of(text), "");
}

TEST(MapLoad, BundledMapsLoad) {
  for (const char* name : {"paper-fig5", "concave-fig1", "u-trap", "eurobot"}) {
    const map::Map m = map::load_map_file(test::source_path(std::string("maps/") + name + ".yaml"));
    EXPECT_FALSE(m.obstacles.empty()) << name;
    EXPECT_NE(m.find_goal("start"), nullptr) << name;
    EXPECT_NE(m.find_goal("target"), nullptr) << name;
  }
}

TEST(MapLoad, EurobotHasWhatTheIssueAsks) {
  const map::Map m = map::load_map_file(test::source_path("maps/eurobot.yaml"));
  EXPECT_GE(m.obstacles.size(), 12u);
  int circles = 0, concave = 0;
  for (const auto& o : m.obstacles) {
    circles += o.circle.has_value();
    concave += !geometry::is_convex(o.polygon);
  }
  EXPECT_GE(circles, 1);
  EXPECT_GE(concave, 1);
  EXPECT_NE(m.robot.find_shape("default"), nullptr);
  EXPECT_NE(m.robot.find_shape("arm_open"), nullptr);
}
