#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "nav/map/load.hpp"
#include "nav/map/symmetry.hpp"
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

// ---- symmetry (map.hpp's Symmetry, nav/map/symmetry.hpp)

namespace {

const char* kSymmetryBase = R"(format: tablenav-map/1
name: s
table: {width_mm: 3000, height_mm: 2000}
robot:
  wheel_base_mm: 280
  max_wheel_speed_mm_s: 400
  max_wheel_accel_mm_s2: 1000
  cycle_s: 0.05
  shapes:
    default: [[-100, 150], [150, 150], [150, -150], [-100, -150]]
)";

// The base map with these obstacle lines and this symmetry line (empty: none).
std::string symmetric_map(const std::string& obstacles, const std::string& symmetry) {
  return std::string(kSymmetryBase) + "obstacles:\n" + obstacles +
         (symmetry.empty() ? "" : "symmetry: " + symmetry + "\n");
}

// Loads the obstacles without a symmetry, then checks them against this one: the check's own
// result, not the loader's message.
map::SymmetryCheck check_with(const std::string& obstacles, map::Symmetry s) {
  map::Map m = map::load_map_string(symmetric_map(obstacles, ""), "m.yaml");
  m.symmetry = std::move(s);
  return map::check_symmetry(m);
}

map::Symmetry across_x(double at_mm, std::vector<std::string> one_sided = {}) {
  return {map::SymmetryAxis::x, at_mm, std::move(one_sided)};
}

constexpr double kPi = std::numbers::pi;

}  // namespace

TEST(MapSymmetry, MirrorAcrossX) {
  const map::Symmetry s = across_x(1500);
  const geometry::Vec2 p = s.mirror(geometry::Vec2{400, 700});
  EXPECT_EQ(p.x, 2600);
  EXPECT_EQ(p.y, 700);
  // Headings: facing +x becomes facing -x, up stays up, and the result is in (-pi, pi].
  EXPECT_DOUBLE_EQ(s.mirror_heading(0.0), kPi);
  EXPECT_DOUBLE_EQ(s.mirror_heading(kPi), 0.0);
  EXPECT_DOUBLE_EQ(s.mirror_heading(-kPi), 0.0);
  EXPECT_DOUBLE_EQ(s.mirror_heading(kPi / 2), kPi / 2);
  EXPECT_DOUBLE_EQ(s.mirror_heading(-kPi / 2), -kPi / 2);
  EXPECT_DOUBLE_EQ(s.mirror_heading(kPi / 4), 3 * kPi / 4);
  EXPECT_DOUBLE_EQ(s.mirror_heading(-kPi / 4), -3 * kPi / 4);
  EXPECT_DOUBLE_EQ(s.mirror_heading(-3 * kPi / 4), -kPi / 4);
  const geometry::Pose q = s.mirror(geometry::Pose{400, 500, 0.0});
  EXPECT_EQ(q.x_mm, 2600);
  EXPECT_EQ(q.y_mm, 500);
  EXPECT_DOUBLE_EQ(q.theta_rad, kPi);
}

TEST(MapSymmetry, MirrorAcrossY) {
  const map::Symmetry s{map::SymmetryAxis::y, 1000, {}};
  const geometry::Vec2 p = s.mirror(geometry::Vec2{400, 300});
  EXPECT_EQ(p.x, 400);
  EXPECT_EQ(p.y, 1700);
  EXPECT_DOUBLE_EQ(s.mirror_heading(kPi / 3), -kPi / 3);
  EXPECT_DOUBLE_EQ(s.mirror_heading(0.0), 0.0);
  EXPECT_DOUBLE_EQ(s.mirror_heading(kPi), kPi) << "-pi is reported as +pi";
  EXPECT_DOUBLE_EQ(s.mirror_heading(-kPi), kPi);
  // A heading more than a turn out is still brought into (-pi, pi].
  EXPECT_NEAR(s.mirror_heading(2 * kPi + 0.5), -0.5, 1e-12);
}

TEST(MapSymmetry, MirroringTwiceIsTheIdentity) {
  const map::Symmetry sx = across_x(1234.5);
  const map::Symmetry sy{map::SymmetryAxis::y, 987.25, {}};
  for (const map::Symmetry* s : {&sx, &sy}) {
    for (int k = -12; k <= 12; ++k) {
      const geometry::Pose p{100.0 + 97.3 * (k + 12), 50.0 + 61.7 * (k + 12), k * kPi / 12};
      const geometry::Pose q = s->mirror(s->mirror(p));
      EXPECT_NEAR(q.x_mm, p.x_mm, 1e-9);
      EXPECT_NEAR(q.y_mm, p.y_mm, 1e-9);
      // Same heading, compared on the circle (k = -12 gives -pi, which comes back as +pi).
      EXPECT_NEAR(std::remainder(q.theta_rad - p.theta_rad, 2 * kPi), 0.0, 1e-12) << k;
      EXPECT_GT(q.theta_rad, -kPi);
      EXPECT_LE(q.theta_rad, kPi);
      // Once is never the identity off the axis, for the heading not along the axis.
      if (k != 6 && k != -6 && s == &sx) {
        EXPECT_GT(std::abs(std::remainder(s->mirror(p).theta_rad - p.theta_rad, 2 * kPi)), 1e-6);
      }
    }
  }
}

TEST(MapSymmetry, MirroredObstacleIsCounterClockwise) {
  const map::Map m = map::load_map_string(
      symmetric_map("  - {name: a, polygon: [[600, 500], [850, 500], [850, 700], [600, 700]]}\n",
                    ""),
      "m.yaml");
  const map::Obstacle image = map::mirror_obstacle(m.obstacles[0], across_x(1500));
  EXPECT_GT(geometry::signed_area(image.polygon), 0.0);
  EXPECT_NEAR(geometry::area(image.polygon), 250.0 * 200.0, 1e-9);
  EXPECT_EQ(image.name, "a");
}

TEST(MapSymmetry, CyclicVertexDistance) {
  const geometry::Polygon a = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  const geometry::Polygon rotated = {{10, 10}, {0, 10}, {0, 0}, {10, 0}};
  EXPECT_EQ(map::cyclic_vertex_distance_mm(a, rotated), 0.0);
  const geometry::Polygon moved = {{10, 10.25}, {0, 10}, {0, 0}, {10, 0}};
  EXPECT_DOUBLE_EQ(map::cyclic_vertex_distance_mm(a, moved), 0.25);
  const geometry::Polygon triangle = {{0, 0}, {10, 0}, {10, 10}};
  EXPECT_TRUE(std::isinf(map::cyclic_vertex_distance_mm(a, triangle)));
  // The reverse order is another polygon's order: not matched (both must be ccw).
  const geometry::Polygon reversed = {{0, 10}, {10, 10}, {10, 0}, {0, 0}};
  EXPECT_GT(map::cyclic_vertex_distance_mm(a, reversed), 1.0);
}

TEST(MapSymmetry, SelfMirroredObstacleOnTheAxis) {
  // A T centred on x = 1500: its own mirror image.
  const auto c = check_with(
      "  - {name: t, polygon: [[1200, 2000], [1200, 1880], [1420, 1880], [1420, 1700], "
      "[1580, 1700], [1580, 1880], [1800, 1880], [1800, 2000]]}\n",
      across_x(1500));
  EXPECT_TRUE(c.holds()) << c.problem;
  EXPECT_EQ(c.on_axis, std::vector<int>{0});
  EXPECT_TRUE(c.pairs.empty());
  // Off the axis by 10 mm, the same T is not its own image.
  EXPECT_FALSE(
      check_with("  - {name: t, polygon: [[1200, 2000], [1200, 1880], [1420, 1880], "
                 "[1420, 1700], [1580, 1700], [1580, 1880], [1800, 1880], [1800, 2000]]}\n",
                 across_x(1510))
          .holds());
}

TEST(MapSymmetry, MirroredPairWithRotatedVertexOrder) {
  // b is a's mirror image listed from another vertex and clockwise (made ccw on loading).
  const std::string obstacles =
      "  - {name: a, polygon: [[700, 1300], [850, 1240], [910, 1390], [760, 1450]]}\n"
      "  - {name: b, polygon: [[2090, 1390], [2240, 1450], [2300, 1300], [2150, 1240]]}\n";
  const auto c = check_with(obstacles, across_x(1500));
  EXPECT_TRUE(c.holds()) << c.problem;
  ASSERT_EQ(c.pairs.size(), 1u);
  EXPECT_EQ(c.pairs[0], (std::pair<int, int>{0, 1}));
  EXPECT_TRUE(c.on_axis.empty());
}

TEST(MapSymmetry, MissingMirrorNamesTheObstacleAndWhereItsImageWouldBe) {
  const auto c = check_with(
      "  - {name: a, polygon: [[600, 500], [850, 500], [850, 700], [600, 700]]}\n", across_x(1500));
  ASSERT_FALSE(c.holds());
  EXPECT_EQ(*c.unmatched, 0);
  EXPECT_NE(c.problem.find("obstacle 'a' has no mirror image across x = 1500 mm"),
            std::string::npos)
      << c.problem;
  EXPECT_NE(c.problem.find("[2400, 700], [2150, 700], [2150, 500], [2400, 500]"), std::string::npos)
      << c.problem;
  EXPECT_NE(c.problem.find("add 'a' to symmetry.one_sided"), std::string::npos) << c.problem;
}

TEST(MapSymmetry, OneSidedObstaclesAreLeftOut) {
  const std::string obstacles =
      "  - {name: a, polygon: [[600, 500], [850, 500], [850, 700], [600, 700]]}\n"
      "  - {name: lone, polygon: [[0, 0], [300, 0], [0, 300]]}\n";
  EXPECT_FALSE(check_with(obstacles, across_x(1500, {"a"})).holds());
  const auto c = check_with(obstacles, across_x(1500, {"a", "lone"}));
  EXPECT_TRUE(c.holds());
  EXPECT_TRUE(c.pairs.empty() && c.on_axis.empty());
  // A listed obstacle is no image for the others: a's mirror listed as one-sided fails a.
  const std::string pair =
      "  - {name: a, polygon: [[600, 500], [850, 500], [850, 700], [600, 700]]}\n"
      "  - {name: b, polygon: [[2150, 500], [2400, 500], [2400, 700], [2150, 700]]}\n";
  const auto d = check_with(pair, across_x(1500, {"b"}));
  ASSERT_FALSE(d.holds());
  EXPECT_NE(d.problem.find("'b' is its mirror image but is listed in symmetry.one_sided"),
            std::string::npos)
      << d.problem;
}

TEST(MapSymmetry, CirclesMirrorAsCircles) {
  const std::string obstacles =
      "  - {name: p, circle: {center: [1100, 1100], radius_mm: 60}}\n"
      "  - {name: q, circle: {center: [1900, 1100], radius_mm: 60, sides: 9}}\n"
      "  - {name: totem, circle: {center: [1500, 900], radius_mm: 125, sides: 7}}\n";
  // Odd side counts: the circumscribed polygons do not mirror onto each other, the discs do.
  const auto c = check_with(obstacles, across_x(1500));
  EXPECT_TRUE(c.holds()) << c.problem;
  EXPECT_EQ(c.pairs.size(), 1u);
  EXPECT_EQ(c.on_axis, std::vector<int>{2});
  // Another radius is no mirror image.
  const auto d = check_with(
      "  - {name: p, circle: {center: [1100, 1100], radius_mm: 60}}\n"
      "  - {name: q, circle: {center: [1900, 1100], radius_mm: 61}}\n",
      across_x(1500));
  ASSERT_FALSE(d.holds());
  EXPECT_NE(d.problem.find("expected a circle of radius 60 mm at (1900, 1100); the nearest, "
                           "'q', is 1.00 mm off"),
            std::string::npos)
      << d.problem;
  // A circle is not matched by a polygon, even one on the same spot.
  EXPECT_FALSE(check_with("  - {name: p, circle: {center: [1100, 1100], radius_mm: 60}}\n"
                          "  - {name: q, polygon: [[1850, 1050], [1950, 1050], [1950, 1150]]}\n",
                          across_x(1500))
                   .holds());
}

TEST(MapSymmetry, ToleranceIsHalfAMillimetre) {
  const auto with_offset = [](double dx_mm) {
    std::ostringstream s;
    s << "  - {name: a, polygon: [[600, 500], [850, 500], [850, 700], [600, 700]]}\n"
      << "  - {name: b, polygon: [[2150, 500], [" << 2400 + dx_mm
      << ", 500], [2400, 700], [2150, 700]]}\n";
    return check_with(s.str(), across_x(1500));
  };
  EXPECT_TRUE(with_offset(0.0).holds());
  EXPECT_TRUE(with_offset(0.49).holds());
  EXPECT_TRUE(with_offset(-0.5).holds());
  const auto c = with_offset(0.51);
  ASSERT_FALSE(c.holds());
  EXPECT_NE(c.problem.find("the nearest, 'b', is 0.51 mm off (at most 0.5 mm)"), std::string::npos)
      << c.problem;
  EXPECT_FALSE(with_offset(-3.0).holds());
}

TEST(MapSymmetry, LoaderReadsAndChecksTheDeclaration) {
  const std::string pair =
      "  - {name: a, polygon: [[600, 500], [850, 500], [850, 700], [600, 700]]}\n"
      "  - {name: b, polygon: [[2150, 500], [2400, 500], [2400, 700], [2150, 700]]}\n"
      "  - {name: lone, polygon: [[0, 0], [300, 0], [0, 300]]}\n";
  const map::Map m = map::load_map_string(
      symmetric_map(pair, "{axis: x, at_mm: 1500, one_sided: [lone]}"), "m.yaml");
  ASSERT_TRUE(m.symmetry.has_value());
  EXPECT_EQ(m.symmetry->axis, map::SymmetryAxis::x);
  EXPECT_EQ(m.symmetry->at_mm, 1500);
  EXPECT_EQ(m.symmetry->one_sided, std::vector<std::string>{"lone"});
  EXPECT_TRUE(m.symmetry->is_one_sided("lone"));
  EXPECT_FALSE(m.symmetry->is_one_sided("a"));
  EXPECT_FALSE(map::load_map_string(symmetric_map(pair, ""), "m.yaml").symmetry.has_value());
  // one_sided may be empty or absent (an empty list), and the declaration's keys come in any order.
  EXPECT_EQ(error_of(symmetric_map(pair, "{one_sided: [lone], at_mm: 1500, axis: x}")), "");
  EXPECT_EQ(error_of(symmetric_map("  - {name: c, polygon: [[1400, 0], [1600, 0], [1500, 90]]}\n",
                                   "{axis: x, at_mm: 1500, one_sided: []}")),
            "");
  // A failed check is an error at the obstacle's entry (line 14, the third obstacle).
  EXPECT_EQ(error_of(symmetric_map(pair, "{axis: x, at_mm: 1500}")),
            "m.yaml:14:5: error: obstacle 'lone' has no mirror image across x = 1500 mm: expected "
            "a polygon [[3000, 300], [2700, 0], [3000, 0]]; if it stands on one side only, add "
            "'lone' to symmetry.one_sided");
}

TEST(MapSymmetry, DeclarationErrors) {
  const std::string rock =
      "  - {name: rock, polygon: [[1400, 600], [1600, 600], [1600, 900], [1400, 900]]}\n";
  const auto err = [&](const std::string& symmetry) {
    return error_of(symmetric_map(rock, symmetry));
  };
  // The symmetry line is line 13.
  EXPECT_EQ(err("{axis: z, at_mm: 1500}"),
            "m.yaml:13:18: error: symmetry.axis must be one of x, y, got 'z'");
  EXPECT_EQ(err("{axis: x, at_mm: 0}"),
            "m.yaml:13:28: error: symmetry.at_mm is 0: the mirror line must cross the table, "
            "strictly between 0 and 3000 along x");
  EXPECT_EQ(err("{axis: x, at_mm: 3000}"),
            "m.yaml:13:28: error: symmetry.at_mm is 3000: the mirror line must cross the table, "
            "strictly between 0 and 3000 along x");
  EXPECT_EQ(err("{axis: y, at_mm: 2500}"),
            "m.yaml:13:28: error: symmetry.at_mm is 2500: the mirror line must cross the table, "
            "strictly between 0 and 2000 along y");
  EXPECT_EQ(err("{axis: x, at_mm: \"1500\"}"),
            "m.yaml:13:28: error: symmetry.at_mm must be a number, got the string \"1500\"");
  EXPECT_EQ(err("{axis: x, at_mm: .nan}"),
            "m.yaml:13:28: error: symmetry.at_mm must be a finite number, got '.nan'");
  EXPECT_EQ(err("{at_mm: 1500}"),
            "m.yaml:13:1: error: symmetry is missing key 'axis': expected x (the halves mirror "
            "across a line x = at_mm) or y (across y = at_mm)");
  EXPECT_EQ(err("{axis: x, at_mm: 1500, side: A}"),
            "m.yaml:13:34: error: unknown key 'side' in symmetry: expected one of axis, at_mm, "
            "one_sided");
  EXPECT_EQ(err("x"),
            "m.yaml:13:11: error: symmetry must be a mapping with keys axis, at_mm, one_sided");
  EXPECT_EQ(err("{axis: x, at_mm: 1500, one_sided: rock}"),
            "m.yaml:13:45: error: symmetry.one_sided must be a list of obstacle names [name, ...]");
  EXPECT_EQ(err("{axis: x, at_mm: 1500, one_sided: [stone]}"),
            "m.yaml:13:46: error: symmetry.one_sided names 'stone', which is not an obstacle of "
            "the map: expected obstacle names");
  EXPECT_EQ(err("{axis: x, at_mm: 1500, one_sided: [rock, rock]}"),
            "m.yaml:13:52: error: symmetry.one_sided lists 'rock' twice");
  // A repeated key is refused like everywhere else.
  EXPECT_NE(err("{axis: x, axis: y, at_mm: 1500}").find("duplicate key 'axis' in symmetry"),
            std::string::npos);
}

TEST(MapSymmetry, BundledMapsDeclareWhatHolds) {
  const map::Map eurobot = map::load_map_file(test::source_path("maps/eurobot.yaml"));
  ASSERT_TRUE(eurobot.symmetry.has_value());
  EXPECT_EQ(eurobot.symmetry->one_sided,
            (std::vector<std::string>{"crate_a", "crate_b", "dock_corner", "ledge", "buoy"}));
  const map::SymmetryCheck e = map::check_symmetry(eurobot);
  EXPECT_TRUE(e.holds());
  EXPECT_EQ(e.pairs.size(), 3u);    // ramps, depots, pillars
  EXPECT_EQ(e.on_axis.size(), 3u);  // stage, wall_middle, totem
  // Every one of them is really one-sided: taken off the list, the check fails on it.
  for (const std::string& name : eurobot.symmetry->one_sided) {
    map::Map m = eurobot;
    std::erase(m.symmetry->one_sided, name);
    const map::SymmetryCheck c = map::check_symmetry(m);
    ASSERT_FALSE(c.holds()) << name;
    EXPECT_EQ(m.obstacles[static_cast<std::size_t>(*c.unmatched)].name, name);
  }
  const map::Map sym = map::load_map_file(test::source_path("tests/scenarios/maps/symmetric.yaml"));
  ASSERT_TRUE(sym.symmetry.has_value());
  EXPECT_TRUE(sym.symmetry->one_sided.empty());
  EXPECT_EQ(map::check_symmetry(sym).pairs.size(), 6u);  // 4 and the vaults
  // Its goals come in mirrored pairs too (the end-to-end mirror test relies on it).
  for (const auto& [a, b] : {std::pair{"start_a", "start_b"}, std::pair{"corner_a", "corner_b"},
                             std::pair{"block_a_face", "block_b_face"}}) {
    const geometry::Pose m = sym.symmetry->mirror(sym.find_goal(a)->pose);
    const geometry::Pose g = sym.find_goal(b)->pose;
    EXPECT_NEAR(m.x_mm, g.x_mm, 1e-9) << a;
    EXPECT_NEAR(m.y_mm, g.y_mm, 1e-9) << a;
    EXPECT_NEAR(std::remainder(m.theta_rad - g.theta_rad, 2 * kPi), 0.0, 1e-12) << a;
  }
  EXPECT_FALSE(map::load_map_file(test::source_path("maps/paper-fig5.yaml")).symmetry.has_value());
  EXPECT_EQ(map::load_map_file(test::source_path("maps/u-trap.yaml")).symmetry->axis,
            map::SymmetryAxis::y);
}

TEST(MapSymmetry, FindMirrorGoal) {
  const map::Map eurobot = map::load_map_file(test::source_path("maps/eurobot.yaml"));
  // start (400, 500, 0) and target (2600, 500, 180) are each other's image.
  EXPECT_EQ(map::find_mirror_goal(eurobot, *eurobot.find_goal("start")),
            eurobot.find_goal("target"));
  EXPECT_EQ(map::find_mirror_goal(eurobot, *eurobot.find_goal("target")),
            eurobot.find_goal("start"));
  // stage_front (1500, 1250, 90) is its own; far_left (450, 1775, 0) has none (far_right is at
  // y = 1750 and faces +x).
  EXPECT_EQ(map::find_mirror_goal(eurobot, *eurobot.find_goal("stage_front")),
            eurobot.find_goal("stage_front"));
  EXPECT_EQ(map::find_mirror_goal(eurobot, *eurobot.find_goal("far_left")), nullptr);
  // A heading that does not mirror is no match: corner_a (400, 1650, 90) and corner_b
  // (2600, 1650, 90) are, but with corner_b turned by 1 degree they are not.
  const map::Map sym = map::load_map_file(test::source_path("tests/scenarios/maps/symmetric.yaml"));
  EXPECT_EQ(map::find_mirror_goal(sym, *sym.find_goal("corner_a")), sym.find_goal("corner_b"));
  map::Map turned = sym;
  for (map::Goal& g : turned.goals) {
    if (g.name == "corner_b") g.pose.theta_rad += std::numbers::pi / 180;
  }
  EXPECT_EQ(map::find_mirror_goal(turned, *turned.find_goal("corner_a")), nullptr);
  // Without a declared symmetry there is no mirror goal.
  map::Map plain = sym;
  plain.symmetry.reset();
  EXPECT_EQ(map::find_mirror_goal(plain, *plain.find_goal("corner_a")), nullptr);
}
