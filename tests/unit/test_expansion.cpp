#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <random>

#include "nav/core/error.hpp"
#include "nav/geometry/expansion.hpp"
#include "nav/geometry/polygon.hpp"
#include "test_support.hpp"

using namespace nav::geometry;
using Kind = ExpandedElement::Kind;
constexpr double pi = std::numbers::pi;

namespace {

struct Case {
  Polygon piece;
  double radius_mm;
};

/// Seeded random convex pieces: hulls of random points in a disc (round pieces), in a thin
/// rotated rectangle (slivers), or a regular-ish polygon with many vertices; radii from tiny to
/// huge.
class PieceGenerator {
 public:
  explicit PieceGenerator(unsigned seed) : rng_(seed) {}

  Case next() {
    std::uniform_int_distribution<int> pick(0, 9);
    const int style = pick(rng_);
    Polygon piece;
    while (piece.size() < 3) {
      const Vec2 center{uniform(-2000, 5000), uniform(-2000, 4000)};
      const double size_mm = std::pow(10.0, uniform(-1, 3.3));
      std::vector<Vec2> pts;
      const int count = std::uniform_int_distribution<int>(3, 60)(rng_);
      if (style < 5) {  // round: points in a disc
        for (int i = 0; i < count; ++i) {
          const double a = uniform(0, 2 * pi), rr = size_mm * std::sqrt(uniform(0, 1));
          pts.push_back(center + rr * Vec2{std::cos(a), std::sin(a)});
        }
      } else if (style < 8) {  // sliver: aspect ratio up to 1e5
        const double width = size_mm * std::pow(10.0, uniform(-5, -1));
        const double rot = uniform(0, 2 * pi);
        for (int i = 0; i < count; ++i) {
          pts.push_back(center +
                        rotated(Vec2{uniform(-size_mm, size_mm), uniform(-width, width)}, rot));
        }
      } else {  // many vertices near a circle, up to 40
        const int sides = std::uniform_int_distribution<int>(20, 40)(rng_);
        const double phase = uniform(0, 2 * pi);
        for (int i = 0; i < sides; ++i) {
          const double a = phase + 2 * pi * (i + uniform(-0.3, 0.3)) / sides;
          pts.push_back(center + size_mm * Vec2{std::cos(a), std::sin(a)});
        }
      }
      piece = convex_hull(pts);
      if (piece.size() > 40) piece.resize(0);  // keep to the 3..40 range the issue asks for
    }
    // Sometimes points on edges, as decomposition leaves them: collinear up to rounding, so their
    // computed turn is tiny and of either sign.
    if (pick(rng_) < 3) {
      for (std::size_t i = 0; i < piece.size() && piece.size() < 40; i += 3) {
        const Vec2 a = piece[i], b = piece[(i + 1) % piece.size()];
        piece.insert(piece.begin() + static_cast<std::ptrdiff_t>(i) + 1,
                     a + (b - a) * uniform(0.1, 0.9));
      }
    }
    const int radius_kind = pick(rng_);
    double r;
    if (radius_kind == 0) {
      r = std::pow(10.0, uniform(-6, -2));  // tiny
    } else if (radius_kind == 1) {
      r = std::pow(10.0, uniform(4, 5));  // huge
    } else if (radius_kind == 2) {
      r = 0.0;
    } else {
      r = uniform(50, 500);  // robot-sized
    }
    return {piece, r};
  }

  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }
  std::mt19937_64& rng() { return rng_; }

 private:
  std::mt19937_64 rng_;
};

double extent_mm(const ExpandedPiece& e) {
  double m = 0;
  for (Vec2 v : e.piece) m = std::max({m, std::abs(v.x), std::abs(v.y)});
  return m;
}

/// Rounding allowance for computed points at this piece's scale.
double point_tol_mm(const ExpandedPiece& e) { return 1e-9 + 1e-13 * (e.radius_mm + extent_mm(e)); }

/// A point of the exact boundary and its outward normal, uniform over the elements.
std::pair<Vec2, Vec2> boundary_point(const ExpandedPiece& e, PieceGenerator& gen) {
  const auto& el =
      e.elements[std::uniform_int_distribution<std::size_t>(0, e.elements.size() - 1)(gen.rng())];
  const double t = gen.uniform(0, 1);
  if (el.kind == Kind::segment) return {el.a + (el.b - el.a) * t, el.normal};
  const Vec2 dir = rotated(el.normal, el.sweep_rad * t);
  return {el.center + el.radius_mm * dir, dir};
}

/// Samples of the exact boundary: ends and interior points of every element.
std::vector<Vec2> boundary_samples(const ExpandedPiece& e, int per_element) {
  std::vector<Vec2> out;
  for (const auto& el : e.elements) {
    for (int j = 0; j <= per_element; ++j) {
      const double t = static_cast<double>(j) / per_element;
      out.push_back(el.kind == Kind::segment
                        ? el.a + (el.b - el.a) * t
                        : el.center + el.radius_mm * rotated(el.normal, el.sweep_rad * t));
    }
  }
  return out;
}

/// Signed distance of p outside the convex ccw polygon's edge lines (> 0 outside).
double outside_by_mm(const Polygon& poly, Vec2 p) {
  double worst = -INFINITY;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2 a = poly[i], b = poly[(i + 1) % poly.size()];
    worst = std::max(worst, -orient(a, b, p) / distance(a, b));
  }
  return worst;
}

/// Vertex budget of the circumscribed polygon: one per vertex for the ceiling, plus the whole
/// turn of 2 pi spent in sub-arcs of the largest admissible angle.
double vertex_budget(const ExpandedPiece& e, double overshoot_mm) {
  const double r = e.radius_mm, d = overshoot_mm;
  const double half_max = std::atan2(std::sqrt(d * (2 * r + d)), r);
  return static_cast<double>(e.piece.size()) + 2 * pi / (2 * half_max);
}

}  // namespace

TEST(Expansion, DistanceToPieceMatchesIndependentOracle) {
  PieceGenerator gen(7);
  for (int c = 0; c < 200; ++c) {
    const Case k = gen.next();
    const Box b = bounding_box(k.piece).inflated(10);
    for (int i = 0; i < 50; ++i) {
      const Vec2 p{gen.uniform(b.min.x, b.max.x), gen.uniform(b.min.y, b.max.y)};
      const double expected =
          locate(k.piece, p, 0.0) == Side::outside ? distance_to_boundary(k.piece, p) : 0.0;
      ASSERT_NEAR(distance_to_piece(k.piece, p), expected, 1e-9);
    }
  }
}

// Acceptance: inside_expanded(p) <=> distance(p, piece) <= r, except within 1e-6 mm of the
// boundary. 10,000 checked points by default, 100,000 with NAV_LONG_TESTS=1, not counting the
// skipped ones.
TEST(Expansion, InsideMatchesDistanceOnRandomPieces) {
  PieceGenerator gen(20240603);
  const int points_wanted = nav::test::scaled(10000);
  constexpr int points_per_piece = 50;
  constexpr double boundary_band_mm = 1e-6;
  int checked = 0, skipped = 0, inside = 0;
  while (checked < points_wanted) {
    const Case k = gen.next();
    const ExpandedPiece e = expand(k.piece, k.radius_mm);
    for (int i = 0; i < points_per_piece; ++i) {
      Vec2 p;
      if (i % 2 == 0) {
        // Near the boundary: offsets from 1e-8 mm to the piece's size, on both sides.
        auto [q, nrm] = boundary_point(e, gen);
        const double off = std::pow(10.0, gen.uniform(-8, 3)) * (gen.uniform(0, 1) < 0.5 ? -1 : 1);
        p = q + off * nrm;
      } else {
        const Box b = e.box.inflated(0.2 * std::max(e.box.width(), e.box.height()));
        p = {gen.uniform(b.min.x, b.max.x), gen.uniform(b.min.y, b.max.y)};
      }
      const double d = distance_to_piece(k.piece, p);
      if (std::abs(d - k.radius_mm) <= boundary_band_mm) {
        ++skipped;
        continue;
      }
      ++checked;
      const bool want = d <= k.radius_mm;
      inside += want ? 1 : 0;
      ASSERT_EQ(inside_expanded(e, p), want) << "p=(" << p.x << ", " << p.y << ") d=" << d
                                             << " r=" << k.radius_mm << " n=" << k.piece.size();
    }
  }
  std::cout << "[ inside ] checked " << checked << " points (" << inside << " inside), " << skipped
            << " within " << boundary_band_mm << " mm of the boundary skipped\n";
  // Near-boundary offsets are log-uniform over 1e-8 .. 1e3 mm, so about 2/11 of them fall in the
  // skipped band.
  EXPECT_LE(skipped, checked / 5);
  EXPECT_GT(inside, checked / 10);
}

TEST(Expansion, RandomPiecesAreValid) {
  PieceGenerator gen(99);
  const int pieces = nav::test::scaled(300);
  for (int c = 0; c < pieces; ++c) {
    const Case k = gen.next();
    const ExpandedPiece e = expand(k.piece, k.radius_mm);
    ASSERT_EQ(find_expansion_defect(e, point_tol_mm(e)), "")
        << "case " << c << " r=" << k.radius_mm;
    // The join is exact, not just within 1e-9 mm.
    for (std::size_t i = 0; i < e.elements.size(); ++i) {
      ASSERT_EQ(e.elements[i].b, e.elements[(i + 1) % e.elements.size()].a);
    }
    // Every point of every element is at distance r from the piece.
    for (Vec2 q : boundary_samples(e, 16)) {
      ASSERT_NEAR(distance_to_piece(e.piece, q), e.radius_mm, point_tol_mm(e));
    }
  }
}

TEST(Expansion, ElementSourcesMapToEdgesAndVertices) {
  PieceGenerator gen(5);
  for (int c = 0; c < 200; ++c) {
    Case k = gen.next();
    if (k.radius_mm == 0) k.radius_mm = 100;
    const ExpandedPiece e = expand(k.piece, k.radius_mm);
    const std::size_t n = e.piece.size();
    for (const auto& el : e.elements) {
      const std::size_t s = static_cast<std::size_t>(el.source);
      ASSERT_LT(s, n);
      if (el.kind == Kind::segment) {
        // The segment's midpoint is nearest to its source edge, at distance r.
        const Vec2 mid = (el.a + el.b) * 0.5;
        ASSERT_NEAR(distance_to_segment(mid, e.piece[s], e.piece[(s + 1) % n]), e.radius_mm,
                    point_tol_mm(e));
      } else {
        // The arc's midpoint is nearest to its source vertex, and the vertex is where edges s-1
        // and s meet.
        const Vec2 mid = el.center + el.radius_mm * rotated(el.normal, 0.5 * el.sweep_rad);
        ASSERT_EQ(el.center, e.piece[s]);
        ASSERT_NEAR(distance(mid, e.piece[s]), distance_to_piece(e.piece, mid), point_tol_mm(e));
        ASSERT_NEAR(distance_to_segment(el.a, e.piece[(s + n - 1) % n], e.piece[s]), e.radius_mm,
                    point_tol_mm(e));
        ASSERT_NEAR(distance_to_segment(el.b, e.piece[s], e.piece[(s + 1) % n]), e.radius_mm,
                    point_tol_mm(e));
      }
    }
  }
}

// Circumscribed polygon: convex, ccw, contains the exact boundary, overshoot within the parameter
// and a vertex count near the minimum.
TEST(Expansion, CircumscribedPolygonOvershoot) {
  for (double overshoot_mm : {0.1, 1.0, 5.0}) {
    PieceGenerator gen(31);
    double worst_mm = 0.0, worst_ratio = 0.0;
    std::size_t vertices = 0;
    const int pieces = nav::test::scaled(200);
    for (int c = 0; c < pieces; ++c) {
      const Case k = gen.next();
      const ExpandedPiece e = expand(k.piece, k.radius_mm, overshoot_mm);
      ASSERT_EQ(find_expansion_defect(e, point_tol_mm(e)), "");
      ASSERT_GT(signed_area(e.circumscribed), 0);
      ASSERT_TRUE(is_convex(e.circumscribed));
      for (Vec2 q : boundary_samples(e, 32))
        ASSERT_LE(outside_by_mm(e.circumscribed, q), point_tol_mm(e));
      const double measured_mm = circumscribed_overshoot(e);
      ASSERT_LE(measured_mm, overshoot_mm + point_tol_mm(e)) << "r=" << k.radius_mm;
      ASSERT_LE(static_cast<double>(e.circumscribed.size()), vertex_budget(e, overshoot_mm));
      worst_mm = std::max(worst_mm, measured_mm);
      if (k.radius_mm >= 50) worst_ratio = std::max(worst_ratio, measured_mm / overshoot_mm);
      vertices += e.circumscribed.size();
    }
    std::cout << "[ overshoot " << overshoot_mm << " mm ] worst measured " << worst_mm
              << " mm, mean " << static_cast<double>(vertices) / pieces << " vertices\n";
    // k is the smallest count that fits, so robot-sized radii come close to the allowance.
    EXPECT_GT(worst_ratio, 0.5);
  }
}

TEST(Expansion, CircumscribedPolygonOfADisc) {
  // A tiny triangle with r = 200: nearly a disc. Exact count for overshoot 1 mm: the whole
  // turn 2 pi in sub-arcs of at most 2 acos(200/201) each.
  const Polygon tri{{0, 0}, {1e-3, 0}, {0, 1e-3}};
  const ExpandedPiece e = expand(tri, 200.0, 1.0);
  const double per_sub_arc = 2 * std::acos(200.0 / 201.0);
  EXPECT_LE(e.circumscribed.size(), static_cast<std::size_t>(std::ceil(2 * pi / per_sub_arc)) + 3);
  EXPECT_GE(e.circumscribed.size(), static_cast<std::size_t>(std::ceil(2 * pi / per_sub_arc)));
  EXPECT_LE(circumscribed_overshoot(e), 1.0);
  EXPECT_GT(circumscribed_overshoot(e), 0.5);
}

TEST(Expansion, Triangle) {
  const Polygon tri{{0, 0}, {100, 0}, {0, 100}};
  const ExpandedPiece e = expand(tri, 10.0);
  ASSERT_EQ(e.elements.size(), 6u);
  const double sweeps[] = {pi / 2, 3 * pi / 4, 3 * pi / 4};
  for (int i = 0; i < 3; ++i) {
    const auto& arc = e.elements[2 * i];
    const auto& seg = e.elements[2 * i + 1];
    EXPECT_EQ(arc.kind, Kind::arc);
    EXPECT_EQ(arc.source, i);
    EXPECT_NEAR(arc.sweep_rad, sweeps[i], 1e-12);
    EXPECT_EQ(seg.kind, Kind::segment);
    EXPECT_EQ(seg.source, i);
  }
  EXPECT_EQ(e.elements[0].a, (Vec2{-10, 0}));  // arc at v0 starts on the offset of edge 2
  EXPECT_EQ(e.elements[0].b, (Vec2{0, -10}));
  EXPECT_NEAR(distance(rotated({1, 0}, e.elements[0].start_angle_rad), {-1, 0}), 0, 1e-15);
  EXPECT_EQ(e.box.min, (Vec2{-10, -10}));
  EXPECT_EQ(e.box.max, (Vec2{110, 110}));
  EXPECT_EQ(find_expansion_defect(e), "");
  EXPECT_LE(circumscribed_overshoot(e), 1.0);
}

TEST(Expansion, Square) {
  const Polygon sq{{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  const ExpandedPiece e = expand(sq, 5.0, 1.0);
  ASSERT_EQ(e.elements.size(), 8u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(e.elements[2 * i].sweep_rad, pi / 2, 1e-15);
    // Vertex i's arc starts in the outward direction of edge i - 1.
    const Vec2 start = rotated({1, 0}, e.elements[2 * i].start_angle_rad);
    EXPECT_NEAR(distance(start, rotated({0, -1}, pi / 2 * (i - 1))), 0, 1e-15);
  }
  EXPECT_EQ(e.elements[1].a, (Vec2{0, -5}));
  EXPECT_EQ(e.elements[1].b, (Vec2{10, -5}));
  EXPECT_EQ(find_expansion_defect(e), "");
  // r(1/cos(pi/4k) - 1) <= 1 first holds for k = 2; 4 arcs give 8 vertices.
  EXPECT_EQ(e.circumscribed.size(), 8u);
  EXPECT_TRUE(inside_expanded(e, {-3, -3}));       // |(-3,-3)| = 4.24 < 5
  EXPECT_FALSE(inside_expanded(e, {-3.6, -3.6}));  // 5.09 > 5
  EXPECT_TRUE(inside_expanded(e, {5, 14.9}));
  EXPECT_FALSE(inside_expanded(e, {5, 15.1}));
  EXPECT_TRUE(inside_expanded(e, {5, 5}));
}

TEST(Expansion, CollinearInputVertexHasNoArc) {
  // Vertex 1 lies on edge 0 -> 2; vertex 4 on edge 3 -> 5 up to rounding (not exact in binary).
  const double x4 = 0.1 * 3;
  const Polygon piece{{0, 0}, {5, 0}, {10, 0}, {10, 10}, {x4, 10 + 0.3 * (10 - x4)}, {0, 13}};
  ASSERT_NE(orient(piece[3], piece[4], piece[5]), 0.0);  // a tiny turn in doubles
  const ExpandedPiece e = expand(piece, 2.0);
  int arcs = 0, segments = 0;
  for (const auto& el : e.elements) {
    (el.kind == Kind::arc ? arcs : segments)++;
    if (el.kind == Kind::arc) {
      EXPECT_NE(el.source, 1);
    }
  }
  EXPECT_EQ(segments, 6);  // every edge keeps its segment and its index
  EXPECT_EQ(e.elements[1].kind, Kind::segment);
  EXPECT_EQ(e.elements[1].source, 0);
  EXPECT_EQ(e.elements[2].kind, Kind::segment);
  EXPECT_EQ(e.elements[2].source, 1);
  EXPECT_EQ(e.elements[1].b, (Vec2{5, -2}));  // the two segments meet at the offset vertex
  EXPECT_EQ(find_expansion_defect(e), "");
  // The circumscribed polygon has no vertex on the straight bottom side.
  for (Vec2 v : e.circumscribed) EXPECT_FALSE(v.x > 0 && v.x < 10 && std::abs(v.y + 2) < 1e-9);
  const ExpandedPiece square = expand(Polygon{{0, 0}, {10, 0}, {10, 10}, {0, 10}}, 2.0);
  EXPECT_LE(e.circumscribed.size(), square.circumscribed.size() + 2);
}

TEST(Expansion, StraightVerticesNearCornersAndOnTheReflexSide) {
  // A straight vertex 1e-7 mm from a corner, one 1e-12 mm on the reflex side of its edge's line,
  // and two straight vertices in a row.
  const Polygon piece{{0, 0}, {1e-7, 0}, {5, 1e-12}, {10, 0}, {10, 4}, {10, 7}, {10, 10}, {0, 10}};
  for (double r : {0.0, 1e-6, 3.0, 1e5}) {
    const ExpandedPiece e = expand(piece, r);
    EXPECT_EQ(find_expansion_defect(e, 1e-9 + 1e-13 * r), "") << "r=" << r;
    int arcs = 0;
    for (const auto& el : e.elements) arcs += el.kind == Kind::arc ? 1 : 0;
    EXPECT_EQ(arcs, r > 0 ? 4 : 0);
    EXPECT_EQ(e.circumscribed.size(),
              expand(Polygon{{0, 0}, {10, 0}, {10, 10}, {0, 10}}, r).circumscribed.size());
    EXPECT_TRUE(inside_expanded(e, {5, -r + 1e-6}));
    EXPECT_FALSE(inside_expanded(e, {5, -r - 1e-6}));
  }
}

TEST(Expansion, RadiusZeroIsThePiece) {
  const Polygon piece{{0, 0}, {5, 0}, {10, 0}, {10, 10}, {0, 10}};
  const ExpandedPiece e = expand(piece, 0.0);
  ASSERT_EQ(e.elements.size(), piece.size());
  for (std::size_t i = 0; i < piece.size(); ++i) {
    EXPECT_EQ(e.elements[i].kind, Kind::segment);
    EXPECT_EQ(e.elements[i].a, piece[i]);
    EXPECT_EQ(e.elements[i].b, piece[(i + 1) % piece.size()]);
  }
  EXPECT_EQ(e.circumscribed,
            (Polygon{{0, 0}, {10, 0}, {10, 10}, {0, 10}}));  // straight vertex dropped
  EXPECT_EQ(e.box.min, (Vec2{0, 0}));
  EXPECT_EQ(e.box.max, (Vec2{10, 10}));
  EXPECT_EQ(circumscribed_overshoot(e), 0.0);
  EXPECT_TRUE(inside_expanded(e, {5, 5}));
  EXPECT_TRUE(inside_expanded(e, {10, 5}));
  EXPECT_FALSE(inside_expanded(e, {10.001, 5}));
  EXPECT_EQ(find_expansion_defect(e), "");
}

TEST(Expansion, VeryAcuteVertex) {
  // Vertex 1 has an interior angle of about 1e-4 rad: its arc sweeps nearly pi.
  const Polygon spike{{0, 0}, {1000, 0.05}, {0, 0.1}};
  for (double r : {1e-3, 1.0, 300.0}) {
    const ExpandedPiece e = expand(spike, r, 1.0);
    ASSERT_EQ(find_expansion_defect(e, 1e-9), "");
    const auto& arc = e.elements[2];
    ASSERT_EQ(arc.kind, Kind::arc);
    EXPECT_EQ(arc.source, 1);
    EXPECT_GT(arc.sweep_rad, pi - 2e-4);
    EXPECT_LT(arc.sweep_rad, pi);
    EXPECT_LE(circumscribed_overshoot(e), 1.0);
    EXPECT_GE(e.circumscribed.size(), 3u);
    EXPECT_TRUE(inside_expanded(e, {1000 + 0.99 * r, 0.05}));
    EXPECT_FALSE(inside_expanded(e, {1000 + 1.01 * r, 0.05}));
  }
}

TEST(Expansion, ThinSliver) {
  // 2000 mm long, 1e-6 mm thick.
  const Polygon sliver{{0, 0}, {2000, 0}, {2000, 1e-6}, {0, 1e-6}};
  const ExpandedPiece e = expand(sliver, 150.0, 1.0);
  EXPECT_EQ(find_expansion_defect(e), "");
  EXPECT_LE(circumscribed_overshoot(e), 1.0);
  EXPECT_TRUE(inside_expanded(e, {1000, 150}));
  EXPECT_FALSE(inside_expanded(e, {1000, 150.001 + 1e-6}));
  EXPECT_TRUE(inside_expanded(e, {1000, -149.999}));
  EXPECT_FALSE(inside_expanded(e, {-150.001, 0}));
  // A sliver triangle, nearly a segment.
  const Polygon needle{{0, 0}, {3000, 0}, {1500, 1e-9}};
  const ExpandedPiece f = expand(needle, 100.0, 1.0);
  EXPECT_EQ(find_expansion_defect(f, 1e-9), "");
  EXPECT_LE(circumscribed_overshoot(f), 1.0);
}

TEST(Expansion, RejectsBrokenInput) {
  const Polygon sq{{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  const Polygon cw(sq.rbegin(), sq.rend());
  EXPECT_THROW(expand(cw, 1.0), nav::Error);
  EXPECT_THROW(expand(Polygon{{0, 0}, {10, 0}, {5, 1}, {10, 10}, {0, 10}}, 1.0),
               nav::Error);  // reflex
  EXPECT_THROW(expand(Polygon{{0, 0}, {10, 0}}, 1.0), nav::Error);
  EXPECT_THROW(expand(Polygon{{0, 0}, {10, 0}, {10, 0}, {0, 10}}, 1.0), nav::Error);
  EXPECT_THROW(expand(sq, -1.0), nav::Error);
  EXPECT_THROW(expand(sq, 1.0, 0.0), nav::Error);
  EXPECT_THROW(expand(sq, 1e9, 1e-9), nav::Error);  // a million-vertex circumscribed polygon
  EXPECT_THROW(expand(Polygon{{0, 0}, {NAN, 0}, {0, 10}}, 1.0), nav::Error);
  // Dents 1e-9 mm deep are real; 1e-11 mm is rounding.
  EXPECT_THROW(expand(Polygon{{0, 0}, {5, 1e-9}, {10, 0}, {10, 10}}, 1.0), nav::Error);
  EXPECT_NO_THROW(expand(Polygon{{0, 0}, {5, 1e-11}, {10, 0}, {10, 10}}, 1.0));
  EXPECT_THROW(expand(Polygon{{0, 0}, {5, 0}, {10, 0}}, 1.0), nav::Error);  // all on one line
  // A pentagram's vertices in star order turn left everywhere but wind twice.
  Polygon star;
  for (int i = 0; i < 5; ++i)
    star.push_back(Vec2{std::cos(4 * pi * i / 5), std::sin(4 * pi * i / 5)} * 100);
  EXPECT_THROW(expand(star, 1.0), nav::Error);
}

TEST(Expansion, TableBorders) {
  const double w = 3000, h = 2000, t = 500;
  const auto borders = table_border_obstacles(w, h, t);
  const Box table{{0, 0}, {w, h}};
  double total_area = 0;
  for (const Polygon& b : borders) {
    ASSERT_EQ(b.size(), 4u);
    EXPECT_GT(signed_area(b), 0);
    EXPECT_TRUE(is_convex(b));
    total_area += area(b);
    // Touches the table from outside: shares boundary, no interior overlap.
    const Box bb = bounding_box(b);
    EXPECT_TRUE(bb.intersects(table));
    EXPECT_TRUE(bb.max.x <= 0 || bb.min.x >= w || bb.max.y <= 0 || bb.min.y >= h);
    EXPECT_GE(std::min(bb.width(), bb.height()), t);
  }
  EXPECT_DOUBLE_EQ(total_area, (w + 2 * t) * (h + 2 * t) - w * h);  // a frame, no overlaps
  // Every point just outside the table is in a border; no point inside is.
  for (Vec2 p : {Vec2{-1, -1}, Vec2{1500, -1}, Vec2{3001, 1000}, Vec2{3001, 2001}, Vec2{-1, 1000},
                 Vec2{1500, 2001}, Vec2{-499, 2499}}) {
    int hits = 0;
    for (const Polygon& b : borders) hits += locate(b, p) == Side::inside ? 1 : 0;
    EXPECT_EQ(hits, 1) << p.x << "," << p.y;
  }
  for (const Polygon& b : borders) EXPECT_EQ(locate(b, {1500, 1000}), Side::outside);
  // Expanded like any other obstacle: a robot centre 100 mm from the wall is clear at r = 99.
  const auto set = expand_obstacles({}, w, h, 99.0);
  ASSERT_EQ(set.size(), 4u);
  for (const auto& e : set) {
    EXPECT_EQ(find_expansion_defect(e), "");
    EXPECT_FALSE(inside_expanded(e, {100, 100}));
  }
  EXPECT_TRUE(inside_expanded(set[0], {1500, 98}));
  EXPECT_TRUE(inside_expanded(set[3], {98, 1000}));
}

TEST(Expansion, ObstacleSetForARobotShape) {
  const Polygon arm_open{{-100, -150}, {150, -150}, {150, -40}, {260, -40},
                         {260, 40},    {150, 40},   {150, 150}, {-100, 150}};
  const double r = expansion_radius(arm_open);
  EXPECT_DOUBLE_EQ(r, std::hypot(260.0, 40.0));
  const std::vector<Polygon> pieces{{{1000, 600}, {1400, 600}, {1400, 900}, {1000, 900}}};
  const auto set = expand_obstacles(pieces, 3000, 2000, r);
  ASSERT_EQ(set.size(), 5u);
  EXPECT_EQ(set[0].piece, pieces[0]);
  EXPECT_EQ(set[0].radius_mm, r);
  EXPECT_EQ(set[1].piece, table_border_obstacles(3000, 2000)[0]);
}
