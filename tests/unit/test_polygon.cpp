#include <gtest/gtest.h>

#include <random>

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

TEST(Polygon, ConvexHullDropsInteriorAndEdgePoints) {
  // Corners in no order, an interior point, a point on an edge, a repeated corner.
  const Polygon hull =
      convex_hull({{10, 10}, {5, 5}, {0, 0}, {10, 0}, {5, 0}, {0, 10}, {10, 10}, {3, 7}});
  EXPECT_EQ(hull, (Polygon{{0, 0}, {10, 0}, {10, 10}, {0, 10}}));
  EXPECT_EQ(convex_hull({{2, 1}, {1, 1}}), (Polygon{{1, 1}, {2, 1}}));
  EXPECT_TRUE(convex_hull({}).empty());
}

TEST(Polygon, ConvexHullOfRandomPointsHoldsThemAll) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-100.0, 100.0);
  for (int round = 0; round < 50; ++round) {
    std::vector<Vec2> points;
    for (int i = 0; i < 3 + round; ++i) points.push_back({u(rng), u(rng)});
    const Polygon hull = convex_hull(points);
    ASSERT_GE(hull.size(), 3U);
    EXPECT_GT(signed_area(hull), 0.0);
    EXPECT_TRUE(is_convex(hull));
    for (const Vec2 p : points) EXPECT_NE(locate(hull, p, 1e-6), Side::outside);
  }
}

TEST(Exact, SimpleAndCollinear) {
  EXPECT_TRUE(exact::is_simple(Polygon{{0, 0}, {10, 0}, {10, 10}, {0, 10}}));
  EXPECT_FALSE(exact::is_simple(Polygon{{0, 0}, {10, 10}, {10, 0}, {0, 10}}));  // bow tie
  EXPECT_TRUE(exact::all_collinear(Polygon{{0, 0}, {1, 1}, {3, 3}}));
  // 0.1 + 0.2 is not 0.3 in binary: the exact predicate sees the tiny turn.
  EXPECT_NE(exact::orientation({0, 0}, {0.1, 0.1}, {0.3, 0.30000000000000004}), 0);
  EXPECT_EQ(exact::orientation({0, 0}, {1, 1}, {2, 2}), 0);
}
