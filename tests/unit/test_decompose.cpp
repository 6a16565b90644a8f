#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "nav/core/error.hpp"
#include "nav/geometry/decompose.hpp"
#include "nav/geometry/exact.hpp"
#include "nav/geometry/polygon.hpp"
#include "random_polygons.hpp"
#include "test_support.hpp"

using namespace nav::geometry;

namespace {

int orientation(Vec2 a, Vec2 b, Vec2 c) { return exact::orientation(a, b, c); }

Polygon ccw_copy(const Polygon& p) {
  Polygon q = p;
  make_counter_clockwise(q);
  return q;
}

std::string polygon_text(const Polygon& p) {
  std::string s = "[";
  char buffer[64];
  for (Vec2 v : p) {
    std::snprintf(buffer, sizeof buffer, "[%.17g, %.17g], ", v.x, v.y);
    s += buffer;
  }
  return s + "]";
}

// --- Exhaustive optimum: the fewest pieces over all sets of non-crossing diagonals. ---

bool on_open_segment(Vec2 a, Vec2 b, Vec2 c) {
  if (orientation(a, b, c) != 0) return false;
  if (a.x != b.x) return (a.x < c.x && c.x < b.x) || (b.x < c.x && c.x < a.x);
  return (a.y < c.y && c.y < b.y) || (b.y < c.y && c.y < a.y);
}

// Open segment (i, j) inside the open polygon: no vertex on it, no edge crossing it, and it
// leaves i into the interior angle.
bool is_diagonal(const Polygon& p, int i, int j) {
  const int n = static_cast<int>(p.size());
  for (int m = 0; m < n; ++m) {
    if (m != i && m != j && on_open_segment(p[i], p[j], p[m])) return false;
    const int e = (m + 1) % n;
    if (m == i || m == j || e == i || e == j) continue;
    if (orientation(p[i], p[j], p[m]) * orientation(p[i], p[j], p[e]) < 0 &&
        orientation(p[m], p[e], p[i]) * orientation(p[m], p[e], p[j]) < 0) {
      return false;
    }
  }
  const Vec2 u = p[i], prev = p[(i + n - 1) % n], next = p[(i + 1) % n], w = p[j];
  if (orientation(prev, u, next) >= 0)
    return orientation(u, next, w) > 0 && orientation(u, w, prev) > 0;
  return !(orientation(u, prev, w) >= 0 && orientation(u, w, next) >= 0);
}

bool diagonals_cross(const Polygon& p, std::pair<int, int> d, std::pair<int, int> e) {
  const auto [a, b] = d;
  const auto [c, f] = e;
  if (a == c || a == f || b == c || b == f) return false;
  return orientation(p[a], p[b], p[c]) * orientation(p[a], p[b], p[f]) < 0 &&
         orientation(p[c], p[f], p[a]) * orientation(p[c], p[f], p[b]) < 0;
}

bool faces_convex(const Polygon& p, const std::vector<std::pair<int, int>>& chosen) {
  std::vector<std::vector<int>> faces(1);
  for (int m = 0; m < static_cast<int>(p.size()); ++m) faces[0].push_back(m);
  for (auto [u, w] : chosen) {
    for (std::size_t f = 0; f < faces.size(); ++f) {
      auto& face = faces[f];
      const auto iu = std::find(face.begin(), face.end(), u);
      const auto iw = std::find(face.begin(), face.end(), w);
      if (iu == face.end() || iw == face.end()) continue;
      std::size_t s = iu - face.begin(), t = iw - face.begin();
      if (s > t) std::swap(s, t);
      std::vector<int> one(face.begin() + s, face.begin() + t + 1);
      std::vector<int> two(face.begin() + t, face.end());
      two.insert(two.end(), face.begin(), face.begin() + s + 1);
      face = std::move(one);
      faces.push_back(std::move(two));
      break;
    }
  }
  for (const auto& face : faces) {
    const std::size_t k = face.size();
    for (std::size_t m = 0; m < k; ++m) {
      if (orientation(p[face[(m + k - 1) % k]], p[face[m]], p[face[(m + 1) % k]]) < 0) return false;
    }
  }
  return true;
}

int exhaustive_minimum_pieces(const Polygon& input) {
  const Polygon p = ccw_copy(input);
  const int n = static_cast<int>(p.size());
  std::vector<bool> reflex(n);
  for (int m = 0; m < n; ++m) reflex[m] = orientation(p[(m + n - 1) % n], p[m], p[(m + 1) % n]) < 0;
  std::vector<std::pair<int, int>> diagonals;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 2; j < n; ++j) {
      if (!(i == 0 && j == n - 1) && is_diagonal(p, i, j)) diagonals.emplace_back(i, j);
    }
  }
  std::vector<std::pair<int, int>> chosen;
  std::function<bool(std::size_t, int)> search = [&](std::size_t from, int left) -> bool {
    int uncovered = 0;
    for (int m = 0; m < n; ++m) {
      if (!reflex[m]) continue;
      bool covered = false;
      for (auto [u, w] : chosen) covered = covered || u == m || w == m;
      uncovered += covered ? 0 : 1;
    }
    if (uncovered > 2 * left) return false;
    if (left == 0) return faces_convex(p, chosen);
    for (std::size_t d = from; d < diagonals.size(); ++d) {
      bool ok = true;
      for (auto c : chosen) ok = ok && !diagonals_cross(p, c, diagonals[d]);
      if (!ok) continue;
      chosen.push_back(diagonals[d]);
      const bool found = search(d + 1, left - 1);
      chosen.pop_back();
      if (found) return true;
    }
    return false;
  };
  for (int count = 0; count <= n - 3; ++count) {
    if (search(0, count)) return count + 1;
  }
  return -1;
}

void expect_valid(const Polygon& polygon, const std::vector<Polygon>& pieces) {
  const PartitionCheck check = check_convex_partition(polygon, pieces);
  EXPECT_TRUE(check.valid) << check.problem << "\npolygon: " << polygon_text(polygon);
  for (const Polygon& piece : pieces) EXPECT_GT(signed_area(piece), 0) << polygon_text(piece);
}

}  // namespace

TEST(Decompose, MethodNames) {
  for (auto m : {DecompositionMethod::keil_snoeyink, DecompositionMethod::cgal_optimal,
                 DecompositionMethod::hertel_mehlhorn}) {
    EXPECT_EQ(parse_decomposition_method(to_string(m)), m);
  }
  EXPECT_STREQ(to_string(DecompositionMethod::cgal_optimal), "cgal-optimal");
  EXPECT_FALSE(parse_decomposition_method("greene").has_value());
}

TEST(Decompose, RejectsBadInput) {
  EXPECT_THROW(decompose_convex(Polygon{{0, 0}, {1, 0}}), nav::Error);
  EXPECT_THROW(decompose_convex(Polygon{{0, 0}, {10, 10}, {10, 0}, {0, 10}}), nav::Error);
  EXPECT_THROW(decompose_convex(Polygon{{0, 0}, {1, 0}, {2, 0}}), nav::Error);
  EXPECT_THROW(decompose_convex(Polygon{{0, 0}, {1, 0}, {0, NAN}}), nav::Error);
}

TEST(Decompose, ConvexInputReturnsItselfCounterClockwise) {
  const Polygon square_cw{{0, 0}, {0, 10}, {10, 10}, {10, 0}};
  const auto pieces = decompose_convex(square_cw);
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_EQ(pieces[0], ccw_copy(square_cw));
  const Polygon with_collinear{{0, 0}, {5, 0}, {10, 0}, {10, 10}, {0, 10}, {0, 5}};
  const auto kept = decompose_convex(with_collinear);
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(kept[0], with_collinear);
}

TEST(Decompose, Triangle) {
  const Polygon tri{{0, 0}, {3, 1}, {1, 2}};
  const auto pieces = decompose_convex(tri);
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_EQ(pieces[0], tri);
}

TEST(Decompose, LShapeTwoPieces) {
  const Polygon l{{0, 0}, {20, 0}, {20, 10}, {10, 10}, {10, 20}, {0, 20}};
  for (auto m : {DecompositionMethod::keil_snoeyink, DecompositionMethod::cgal_optimal,
                 DecompositionMethod::hertel_mehlhorn}) {
    const auto pieces = decompose_convex(l, m);
    EXPECT_EQ(pieces.size(), 2u) << to_string(m);
    expect_valid(l, pieces);
  }
}

// The concave obstacle of the paper's Fig. 1: a U with a notch needs three pieces.
TEST(Decompose, PaperFigure1ConcaveObstacle) {
  const Polygon u{{0, 0},     {300, 0},   {300, 200}, {200, 200},
                  {200, 100}, {100, 100}, {100, 200}, {0, 200}};
  const auto pieces = decompose_convex(u);
  EXPECT_EQ(pieces.size(), 3u);
  expect_valid(u, pieces);
  EXPECT_EQ(static_cast<int>(pieces.size()), exhaustive_minimum_pieces(u));
}

// A reflex vertex whose only saving diagonal continues an edge: one piece gets a 180° angle there.
TEST(Decompose, DiagonalAlongEdgeExtension) {
  const Polygon p{{0, 0}, {1, 0}, {2, -1}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  for (int start = 0; start < static_cast<int>(p.size()); ++start) {
    Polygon rotated(p.begin() + start, p.end());
    rotated.insert(rotated.end(), p.begin(), p.begin() + start);
    const auto pieces = decompose_convex(rotated);
    EXPECT_EQ(pieces.size(), 2u) << "start " << start;
    expect_valid(rotated, pieces);
  }
}

// A comb: teeth of width 10 on a 10 mm strip over a floor with a vertex every 10 mm (a collinear
// run). Each tooth is cut off at its base by one diagonal joining its two reflex base corners,
// the leftmost one ending at the collinear vertex (0, 10): teeth + 1 pieces, the lower bound.
TEST(Decompose, CombWithCollinearRuns) {
  const int teeth = 6;
  Polygon comb;
  for (int t = 0; t <= 2 * teeth; ++t) comb.push_back({10.0 * t, 0});
  comb.push_back({20.0 * teeth, 10});
  for (int t = teeth - 1; t >= 0; --t) {
    comb.push_back({20.0 * t + 10, 10});
    comb.push_back({20.0 * t + 10, 40});
    comb.push_back({20.0 * t, 40});
    comb.push_back({20.0 * t, 10});
  }
  ASSERT_TRUE(exact::is_simple(comb)) << polygon_text(comb);
  const auto pieces = decompose_convex(comb);
  expect_valid(comb, pieces);
  EXPECT_EQ(pieces.size(), static_cast<std::size_t>(teeth + 1));
  const auto reference = decompose_convex(comb, DecompositionMethod::cgal_optimal);
  EXPECT_LE(pieces.size(), reference.size());

  // A T upside down over a collinear floor: one diagonal joins both reflex corners.
  const Polygon t_shape{{0, 0},   {10, 0},  {20, 0},  {30, 0},  {30, 10},
                        {20, 10}, {20, 20}, {10, 20}, {10, 10}, {0, 10}};
  const auto t_pieces = decompose_convex(t_shape);
  expect_valid(t_shape, t_pieces);
  EXPECT_EQ(t_pieces.size(), 2u);
  EXPECT_EQ(static_cast<int>(t_pieces.size()), exhaustive_minimum_pieces(t_shape));
}

// A square spiral corridor 10 mm wide: no two reflex corners see each other, so the minimum is
// one piece more than the number of reflex vertices.
TEST(Decompose, Spiral) {
  const int dirs[4][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
  std::vector<Vec2> path{{0, 0}};
  double len = 200;
  for (int s = 0; s < 10; ++s) {
    path.push_back(path.back() + Vec2{dirs[s % 4][0] * len, dirs[s % 4][1] * len});
    if (s % 2 == 1) len -= 20;
  }
  Polygon left, right;  // the path offset by 5 mm to both sides (axis-parallel, so exact)
  for (std::size_t m = 0; m < path.size(); ++m) {
    const Vec2 in = m > 0 ? path[m] - path[m - 1] : path[1] - path[0];
    const Vec2 out = m + 1 < path.size() ? path[m + 1] - path[m] : in;
    const Vec2 n_in = perp(in / norm(in)), n_out = perp(out / norm(out));
    const Vec2 corner = (m == 0 || m + 1 == path.size()) ? n_in : n_in + n_out;
    left.push_back(path[m] + corner * 5);
    right.push_back(path[m] - corner * 5);
  }
  Polygon spiral = right;
  spiral.insert(spiral.end(), left.rbegin(), left.rend());
  make_counter_clockwise(spiral);
  ASSERT_TRUE(exact::is_simple(spiral));
  const auto pieces = decompose_convex(spiral);
  expect_valid(spiral, pieces);
  EXPECT_EQ(pieces.size(), reflex_vertices(spiral).size() + 1);
  EXPECT_LE(pieces.size(), decompose_convex(spiral, DecompositionMethod::cgal_optimal).size());
}

TEST(PartitionCheck, RejectsWrongPartitions) {
  const Polygon square{{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  const Polygon l{{0, 0}, {20, 0}, {20, 10}, {10, 10}, {10, 20}, {0, 20}};
  EXPECT_TRUE(check_convex_partition(square, {square}).valid);
  // Gap: one triangle of the square.
  auto gap = check_convex_partition(square, {{{0, 0}, {10, 0}, {10, 10}}});
  EXPECT_FALSE(gap.valid);
  EXPECT_NE(gap.problem.find("gap"), std::string::npos) << gap.problem;
  // Overlap: both triangulations' triangles at once.
  auto overlap = check_convex_partition(
      square,
      {{{0, 0}, {10, 0}, {10, 10}}, {{0, 0}, {10, 10}, {0, 10}}, {{0, 0}, {10, 0}, {0, 10}}});
  EXPECT_FALSE(overlap.valid);
  EXPECT_NE(overlap.problem.find("overlap"), std::string::npos) << overlap.problem;
  // Non-convex piece: the L itself.
  auto concave = check_convex_partition(l, {l});
  EXPECT_FALSE(concave.valid);
  EXPECT_NE(concave.problem.find("not convex"), std::string::npos) << concave.problem;
  // Clockwise piece.
  EXPECT_FALSE(check_convex_partition(square, {{{0, 0}, {0, 10}, {10, 10}, {10, 0}}}).valid);
  // A piece outside the polygon (the L's notch) with the right total area.
  auto outside = check_convex_partition(
      l, {{{0, 0}, {20, 0}, {20, 10}, {0, 10}}, {{10, 10}, {20, 10}, {20, 20}, {10, 20}}});
  EXPECT_FALSE(outside.valid);
  // Steiner vertex.
  EXPECT_FALSE(
      check_convex_partition(square, {{{0, 0}, {10, 0}, {10, 10}, {0, 10}, {0, 5}}}).valid);
  // A dent of one unit in the last place: only an exact test sees the piece is not convex.
  const Polygon dent{{0, 0}, {10, 0}, {10, 10}, {5, std::nextafter(10.0, 0.0)}, {0, 10}};
  EXPECT_FALSE(check_convex_partition(dent, {dent}).valid);
  const auto dent_pieces = decompose_convex(dent);
  EXPECT_EQ(dent_pieces.size(), 2u);
  expect_valid(dent, dent_pieces);
}

TEST(Decompose, ExhaustiveOracleSmallCases) {
  EXPECT_EQ(exhaustive_minimum_pieces({{0, 0}, {20, 0}, {20, 10}, {10, 10}, {10, 20}, {0, 20}}), 2);
  EXPECT_EQ(exhaustive_minimum_pieces({{0, 0}, {10, 0}, {10, 10}, {0, 10}}), 1);
}

// A reference method's partition; empty (so invalid) when CGAL reports a failed pre- or
// postcondition, which it checks in debug builds.
std::vector<Polygon> reference_partition(const Polygon& polygon, DecompositionMethod method) {
  try {
    return decompose_convex(polygon, method);
  } catch (const nav::Error&) {
    return {};
  }
}

// Drops vertices with a straight angle (exactly), for references that mishandle them.
Polygon without_collinear(const Polygon& p) {
  Polygon out;
  const std::size_t n = p.size();
  for (std::size_t m = 0; m < n; ++m) {
    if (orientation(p[(m + n - 1) % n], p[m], p[(m + 1) % n]) != 0) out.push_back(p[m]);
  }
  return out;
}

// The randomized property test: every Keil-Snoeyink result is a valid convex partition, never
// has more pieces than a valid CGAL optimal partition or Hertel-Mehlhorn, and for n <= 10 equals
// the exhaustive optimum. CGAL's partitions are checked too: when the one of the polygon is
// invalid (CGAL mishandles collinear vertices), the reference is CGAL's partition of the
// polygon without its collinear vertices, whose optimum can only be larger. Cases where CGAL's
// "optimal" partition has more pieces are counted and the first ones printed.
TEST(Decompose, RandomPolygonsAgainstReferences) {
  const int cases = nav::test::scaled(500);
  nav::test::Rng rng(20240603);
  int cgal_more = 0, cgal_more_reduced = 0, cgal_invalid = 0, cgal_reduced_invalid = 0,
      hm_invalid = 0;
  int exhaustive_checked = 0, total_pieces = 0, max_n = 0;
  double ks_s = 0, cgal_s = 0;
  using Clock = std::chrono::steady_clock;
  for (int c = 0; c < cases; ++c) {
    const nav::test::RandomCase rc = nav::test::random_case(rng);
    const Polygon& polygon = rc.polygon;
    const std::string where = "case " + std::to_string(c) + " (" + rc.kind +
                              ", n=" + std::to_string(polygon.size()) + ")";
    max_n = std::max(max_n, static_cast<int>(polygon.size()));
    const auto t0 = Clock::now();
    const auto ks = decompose_convex(polygon);
    const auto t1 = Clock::now();
    auto cgal = reference_partition(polygon, DecompositionMethod::cgal_optimal);
    const auto t2 = Clock::now();
    ks_s += std::chrono::duration<double>(t1 - t0).count();
    cgal_s += std::chrono::duration<double>(t2 - t1).count();
    const PartitionCheck check = check_convex_partition(polygon, ks);
    ASSERT_TRUE(check.valid) << where << ": " << check.problem << "\n" << polygon_text(polygon);
    total_pieces += static_cast<int>(ks.size());

    const PartitionCheck cgal_check = check_convex_partition(polygon, cgal);
    bool cgal_valid = cgal_check.valid, used_reduced = false;
    if (!cgal_valid) {
      used_reduced = true;
      if (++cgal_invalid <= 3) {
        std::printf("  cgal-optimal invalid: %s: %s\n", where.c_str(), cgal_check.problem.c_str());
      }
      const Polygon reduced = without_collinear(polygon);
      if (exact::is_simple(reduced)) {
        cgal = reference_partition(reduced, DecompositionMethod::cgal_optimal);
        cgal_valid = check_convex_partition(reduced, cgal).valid;
      }
      if (!cgal_valid) ++cgal_reduced_invalid;
    }
    if (cgal_valid) {
      EXPECT_LE(ks.size(), cgal.size()) << where << "\n" << polygon_text(polygon);
      if (ks.size() < cgal.size() && used_reduced) ++cgal_more_reduced;
      if (ks.size() < cgal.size() && !used_reduced && ++cgal_more <= 10) {
        std::printf("  cgal-optimal not optimal: %s: keil-snoeyink %zu, cgal %zu\n", where.c_str(),
                    ks.size(), cgal.size());
      }
    }
    const auto hm = reference_partition(polygon, DecompositionMethod::hertel_mehlhorn);
    if (check_convex_partition(polygon, hm).valid) {
      EXPECT_LE(ks.size(), hm.size()) << where << "\n" << polygon_text(polygon);
    } else {
      ++hm_invalid;
    }
    if (polygon.size() <= 10) {
      ++exhaustive_checked;
      EXPECT_EQ(static_cast<int>(ks.size()), exhaustive_minimum_pieces(polygon))
          << where << "\n"
          << polygon_text(polygon);
    }
  }
  std::printf(
      "%d random polygons (n <= %d): %d pieces, all valid; %d equal to the exhaustive optimum "
      "(n <= 10)\n"
      "cgal-optimal: more pieces than keil-snoeyink in %d; invalid (a non-convex piece) in %d, "
      "and without collinear vertices still invalid in %d, more pieces in %d; "
      "hertel-mehlhorn invalid in %d\n"
      "time keil-snoeyink %.3f s, cgal-optimal %.3f s\n",
      cases, max_n, total_pieces, exhaustive_checked, cgal_more, cgal_invalid, cgal_reduced_invalid,
      cgal_more_reduced, hm_invalid, ks_s, cgal_s);
}
