#include <gtest/gtest.h>

#include "nav/geometry/exact.hpp"
#include "nav/geometry/polygon.hpp"

using namespace nav::geometry;

TEST(Polygon, AreaAndOrientation) {
  Polygon sq{{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  EXPECT_DOUBLE_EQ(signed_area(sq), 100.0);
  Polygon cw(sq.rbegin(), sq.rend());
  EXPECT_DOUBLE_EQ(signed_area(cw), -100.0);
  make_counter_clockwise(cw);
  EXPECT_DOUBLE_EQ(signed_area(cw), 100.0);
}

TEST(Polygon, ReflexVerticesOfAnL) {
  Polygon l{{0, 0}, {20, 0}, {20, 10}, {10, 10}, {10, 20}, {0, 20}};
  EXPECT_EQ(reflex_vertices(l), std::vector<int>{3});
  EXPECT_FALSE(is_convex(l));
}

TEST(Polygon, Locate) {
  Polygon sq{{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  EXPECT_EQ(locate(sq, {5, 5}), Side::inside);
  EXPECT_EQ(locate(sq, {10, 5}), Side::boundary);
  EXPECT_EQ(locate(sq, {0, 0}), Side::boundary);
  EXPECT_EQ(locate(sq, {11, 5}), Side::outside);
  EXPECT_EQ(locate(sq, {-1, 0}), Side::outside);  // ray through a vertex
}

TEST(Exact, SimpleAndCollinear) {
  EXPECT_TRUE(exact::is_simple(Polygon{{0, 0}, {10, 0}, {10, 10}, {0, 10}}));
  EXPECT_FALSE(exact::is_simple(Polygon{{0, 0}, {10, 10}, {10, 0}, {0, 10}}));  // bow tie
  EXPECT_TRUE(exact::all_collinear(Polygon{{0, 0}, {1, 1}, {3, 3}}));
  // 0.1 + 0.2 is not 0.3 in binary: the exact predicate sees the tiny turn.
  EXPECT_NE(exact::orientation({0, 0}, {0.1, 0.1}, {0.3, 0.30000000000000004}), 0);
  EXPECT_EQ(exact::orientation({0, 0}, {1, 1}, {2, 2}), 0);
}
