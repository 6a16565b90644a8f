// nav/geometry/parse.hpp: the one spelling of points and poses on every tool's command line.
#include <gtest/gtest.h>

#include <numbers>
#include <string>

#include "nav/core/error.hpp"
#include "nav/geometry/parse.hpp"

using namespace nav::geometry;

namespace {

std::string message_of(void (*f)()) {
  try {
    f();
  } catch (const nav::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ParsePoint, AcceptedSpellings) {
  EXPECT_EQ(*try_parse_point("100,200"), (Vec2{100, 200}));
  EXPECT_EQ(*try_parse_point("-1.5,2e3"), (Vec2{-1.5, 2000}));
  EXPECT_EQ(*try_parse_point("+1,+.5"), (Vec2{1, 0.5}));
  EXPECT_EQ(*try_parse_point(" 100 , 200 "), (Vec2{100, 200}));  // spaces round each number
  EXPECT_EQ(*try_parse_point("\t7,8\t"), (Vec2{7, 8}));
  EXPECT_EQ(*try_parse_point("5.,-0"), (Vec2{5, 0}));
}

TEST(ParsePoint, RejectedSpellings) {
  for (const char* bad : {"",        "1",     "1,",    ",1",     "1,2,",  "1,,2",   "1;2",
                          "1 2",     "1,2x",  "x1,2",  "0x10,2", "inf,0", "0,-inf", "nan,0",
                          "1e999,0", "+-1,2", "++1,2", "+ 1,2",  "- 1,2", "1,2,3",  "1.2.3,4"}) {
    EXPECT_FALSE(try_parse_point(bad)) << bad;
  }
}

TEST(ParsePose, DegreesBecomeRadians) {
  const Pose p = *try_parse_pose("100, 200, 90");
  EXPECT_EQ(p.x_mm, 100);
  EXPECT_EQ(p.y_mm, 200);
  // deg * pi / 180, in that order (what the tools did before the parsers were one).
  EXPECT_EQ(p.theta_rad, 90 * std::numbers::pi / 180.0);
  EXPECT_EQ(try_parse_pose("0,0,-45")->theta_rad, -45 * std::numbers::pi / 180.0);
  EXPECT_FALSE(try_parse_pose("1,2"));
  EXPECT_FALSE(try_parse_pose("1,2,nan"));
  EXPECT_FALSE(try_parse_pose("1,2,3,4"));
}

TEST(ParsePointOrPose, HeadingOnlyWhenGiven) {
  const PointOrPose a = *try_parse_point_or_pose("1,2");
  EXPECT_FALSE(a.has_heading);
  EXPECT_EQ(a.pose.theta_rad, 0.0);
  const PointOrPose b = *try_parse_point_or_pose("1,2,180");
  EXPECT_TRUE(b.has_heading);
  EXPECT_EQ(b.pose.theta_rad, std::numbers::pi);
  EXPECT_FALSE(try_parse_point_or_pose("1"));
}

TEST(ParseNumbers, ExactCount) {
  EXPECT_EQ(*parse_numbers("0,0,3000,2000", 4), (std::vector<double>{0, 0, 3000, 2000}));
  EXPECT_FALSE(parse_numbers("0,0,3000", 4));
  EXPECT_EQ(*parse_numbers("-200, 300", 2), (std::vector<double>{-200, 300}));
}

TEST(ParseErrors, NameTheOptionAndTheForm) {
  EXPECT_EQ(message_of([] { parse_point("1", "--from"); }), "--from '1': expected X,Y (mm)");
  EXPECT_EQ(message_of([] { parse_pose("1,2", "--start"); }),
            "--start '1,2': expected X,Y,DEG (mm, mm, degrees)");
  EXPECT_EQ(message_of([] { parse_point_or_pose("a,b", "--goal"); }),
            "--goal 'a,b': expected X,Y (mm) or X,Y,DEG (mm, mm, degrees)");
  EXPECT_EQ(parse_point("3,4", "--to"), (Vec2{3, 4}));
}
