#include "nav/collision/free_distance.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "nav/geometry/distance.hpp"

namespace nav::collision {
namespace {

using geometry::Box;
using geometry::cross;
using geometry::distance2_to_segment;
using geometry::dot;
using geometry::norm;
using geometry::norm2;
using geometry::perp;
using geometry::segment_distance2;
using geometry::Vec2;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTwoPi = 2.0 * std::numbers::pi;
/// A point this close to an edge at the start is in contact with it (not overlapping): rounding
/// of poses put in contact on purpose, docking. Deeper is an overlap.
constexpr double kTouchMm = 1e-9;
/// After a contact present at the start that does not block, roots this close to the start
/// position are that same contact and are passed over.
constexpr double kSkipMm = 1e-7;
/// Slack of the segment parameter, so that hits at segment ends are never lost to rounding.
constexpr double kParamTol = 1e-12;
/// Relative size below which a velocity component counts as tangent.
constexpr double kRateTol = 1e-12;
/// Steps 1 and 2 only drop what is clearly out of reach by this much (rounding of the path).
constexpr double kFilterMarginMm = 1e-6;
/// Step 3's radius bands (fast rotations) are widened by this plus 1e-12 of the radius: a pair
/// they drop misses by far more than the rounding of the exact test (and than kTouchMm).
constexpr double kBandMarginMm = 1e-6;
/// A vertex inside counts as deeper along a motion once this much deeper than at the start
/// (rounding).
constexpr double kDeeperMm = 1e-9;
/// first_deeper_progress handles polygons of up to this many vertices (the robot's are at most
/// max_robot_vertices); a larger piece counts as deepened at once (never seen: pieces of the
/// bundled maps have at most a few dozen).
constexpr int kMaxOverlapVertices = 256;

/// A convex counter-clockwise polygon as the query sees it: a piece of the world or a moving
/// obstacle (normals computed when needed).
struct PieceView {
  const Vec2* v = nullptr;
  const Vec2* n = nullptr;  // outward unit edge normals, or null
  int count = 0;
  Box box;        // expanded box
  Box piece_box;  // of the vertices
  Contact id;
  Vec2 vertex(int i) const { return v[i]; }
  Vec2 next_vertex(int i) const { return v[i + 1 == count ? 0 : i + 1]; }
  Vec2 normal(int i) const {
    if (n != nullptr) return n[i];
    const Vec2 d = next_vertex(i) - v[i];
    return Vec2{d.y, -d.x} / norm(d);
  }
};

/// Fixed-size storage left uninitialised (Vec2's member initialisers would zero 1 KB per query).
template <int N>
struct VecBuffer {
  union {
    Vec2 v[N];
  };
  VecBuffer() {}
  Vec2& operator[](int i) { return v[i]; }
  const Vec2& operator[](int i) const { return v[i]; }
};

struct Query {
  bool rotation = false;  // arcs and turns in place rotate about C; straight lines translate
  Vec2 F;                 // fulcrum at the start
  Vec2 offset;            // C - F; relative vectors x - C are formed as (x - F) - offset
  double spin = 1.0;      // rotation sense: +1 counter-clockwise
  Vec2 u;                 // translation direction (unit)
  double limit = 0.0;     // largest angle (rad) or translation (mm) searched
  int nr = 0;
  VecBuffer<max_robot_vertices> rv;    // robot vertices, world, at the start
  VecBuffer<max_robot_vertices> rrel;  // rv - C
  VecBuffer<max_robot_vertices> rn;    // outward unit normals of robot edges, world
  // Fast rotations: every point of the robot keeps its distance to C. A robot vertex can only
  // meet an obstacle edge whose distances to C span its own, and an obstacle vertex only a robot
  // edge whose distances span the vertex's (squared, widened by kBandMarginMm).
  bool bands = false;
  double rho2[max_robot_vertices];      // |rrel[j]|^2
  double edge_lo2[max_robot_vertices];  // band of robot edge j
  double edge_hi2[max_robot_vertices];
  Box robot_box;  // of rv
  // The fulcrum's path as chords, each within sag[k] of its arc (steps 1 and 2).
  int chords = 1;
  std::array<Vec2, 5> cp;
  std::array<double, 4> sag{};
  std::array<Box, 4> reach_box;  // chord k's box grown by its reach (fast step 2)
  Box path_box;
  double reach_mm = 0.0;  // robot circumradius + margin
  bool prefilter = true;
  bool fast_filters = true;
  double limit_key = 0.0;  // `limit` as an order key (see angle_key)
  // Answer so far: an order key (mm for translations, angle_key for rotations) and, for
  // rotations, the (cos, sin) direction of the best angle, scaled (atan2 only once at the end).
  double best = kInf;
  Vec2 best_cs{1.0, 0.0};
  Contact contact;
  bool overlap = false;
  bool deepens = false;

  Vec2 rel(Vec2 x) const { return (x - F) - offset; }
  /// Velocity direction of the robot's point x (x_rel = x - C), scaled by `sense` (-1 for an
  /// obstacle point seen from the robot).
  Vec2 velocity(Vec2 x_rel, double sense) const {
    return rotation ? perp(x_rel) * (spin * sense) : u * sense;
  }
};

Vec2 closest_on_segment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double len2 = norm2(ab);
  if (len2 == 0) return a;
  return a + ab * std::clamp(dot(p - a, ab) / len2, 0.0, 1.0);
}

/// -1 when a point at x (x_rel = x - C) moving with `sense` goes into the side of the line with
/// outward normal n, or along it (touching persists); +1 when it leaves. Tangent motion is
/// decided by the curvature of the rotation.
int approach(const Query& q, Vec2 x_rel, double sense, Vec2 n) {
  const Vec2 vel = q.velocity(x_rel, sense);
  const double r1 = dot(vel, n), scale = norm(vel);
  if (r1 < -kRateTol * scale) return -1;
  if (r1 > kRateTol * scale) return 1;
  if (q.rotation && dot(-x_rel, n) > kRateTol * norm(x_rel)) return 1;  // curves away
  return -1;
}

/// Does a contact present at the start between the moving point x and edge a -> b (outward
/// normal n; n_prev, n_next of the solid's neighbouring edges) block the motion? At a vertex of
/// the solid (a vertex-on-vertex contact) the motion must leave both edges.
bool start_blocks(const Query& q, Vec2 x, Vec2 x_rel, double sense, Vec2 a, Vec2 b, Vec2 n,
                  Vec2 n_prev, Vec2 n_next) {
  const int here = approach(q, x_rel, sense, n);
  if (norm2(x - a) <= kTouchMm * kTouchMm) {
    return here <= 0 || approach(q, x_rel, sense, n_prev) <= 0;
  }
  if (norm2(x - b) <= kTouchMm * kTouchMm) {
    return here <= 0 || approach(q, x_rel, sense, n_next) <= 0;
  }
  return here <= 0;
}

bool touches_at_start(Vec2 x, Vec2 a, Vec2 b, Vec2 n) {
  const double sd = dot(x - a, n);
  if (sd > kTouchMm || sd < -kTouchMm) return false;
  return distance2_to_segment(x, a, b) <= kTouchMm * kTouchMm;
}

/// A cheap key, increasing with the angle atan2(y, x) taken in [0, 2pi): in [0, 4).
double angle_key(double y, double x) {
  const double r = y / (std::abs(x) + std::abs(y));
  if (x < 0) return 2.0 - r;
  return y >= 0 ? r : 4.0 + r;
}

/// Smallest rotation angle in (0, limit) below `best` at which point x (p = x - C), turning with
/// `sense` relative to the segment a -> b (arel = a - C, outward normal n), reaches the segment
/// from outside. The circle through x about C meets the segment where |w|^2 + 2 p.w = 0 with
/// w = (a - x) + t (b - a): small vectors only, so a far-away centre (a huge radius) loses no
/// precision. Exits (a point inside leaving) are passed over.
double rotation_hit(const Query& q, Vec2 x, Vec2 p, double sense, Vec2 a, Vec2 b, Vec2 arel, Vec2 n,
                    bool skip_start, double best, Vec2* at, Vec2* cs) {
  const double spin = q.spin * sense;
  const Vec2 d = b - a, e = a - x;
  const double qa = norm2(d);
  const double qb = dot(d, arel);
  const double qc = norm2(e) + 2.0 * dot(p, e);
  // f(t) = qa t^2 + 2 qb t + qc is |q(t) - C|^2 - |p|^2. Both ends inside the circle: no root in
  // [0, 1]; both outside: roots only around the parabola's vertex, if it lies in (0, 1).
  const double f1 = qa + 2.0 * qb + qc;
  const double slack = 1e-12 * (qa + std::abs(qc));
  if (qc < -slack && f1 < -slack) return best;
  if (qc > slack && f1 > slack && (qb >= 0 || qb <= -qa)) return best;
  double disc = qb * qb - qa * qc;
  if (disc < 0) {
    if (disc < -1e-14 * (qb * qb + std::abs(qa * qc))) return best;
    disc = 0;  // tangent within rounding: touching counts
  }
  const double sq = std::sqrt(disc);
  const double qq = -(qb + std::copysign(sq, qb));
  double ts[2] = {0.0, 0.0};
  int nt = 1;
  if (qq != 0) {
    ts[0] = qq / qa;
    ts[1] = qc / qq;
    nt = 2;
  }
  const double p2 = norm2(p);
  for (int k = 0; k < nt; ++k) {
    const double t = ts[k];
    if (!(t >= -kParamTol && t <= 1.0 + kParamTol)) continue;
    const Vec2 w = e + d * std::clamp(t, 0.0, 1.0);
    if (skip_start && norm2(w) <= kSkipMm * kSkipMm) continue;
    const double sn = spin * cross(p, w), cs_ = p2 + dot(p, w);
    const double key = angle_key(sn, cs_);
    if (!(key < best) || key > q.limit_key) continue;
    const Vec2 xq = p + w;                                        // contact point - C
    if (dot(perp(xq) * spin, n) > kRateTol * norm(xq)) continue;  // leaving: an exit
    best = key;
    *at = x + w;
    *cs = {cs_, sn};
  }
  return best;
}

/// The same for a translation along `sense` * u (mm).
double translation_hit(const Query& q, Vec2 x, double sense, Vec2 a, Vec2 b, Vec2 n,
                       bool skip_start, double best, Vec2* at) {
  const Vec2 dir = q.u * sense;
  const double rate = dot(dir, n);
  if (rate > kRateTol) return best;  // moving out of the edge's half-plane
  const Vec2 d = b - a, e = a - x;
  double tau = kInf;
  if (rate >= -kRateTol) {
    // Along the edge's line: touches the nearer end when it runs on the line.
    if (std::abs(cross(e, dir)) > kTouchMm) return best;
    const double t0 = dot(e, dir), t1 = dot(b - x, dir);
    const double lo = std::min(t0, t1);
    if (lo < 0) return best;  // on the segment now (a start contact) or moving away from it
    tau = lo;
  } else {
    const double den = cross(dir, d);
    if (den == 0) return best;
    const double t = cross(e, dir) / den;
    if (!(t >= -kParamTol && t <= 1.0 + kParamTol)) return best;
    tau = cross(e, d) / den;
    if (tau < 0) return best;
  }
  if (skip_start && tau <= kSkipMm) return best;
  if (!(tau < best) || tau > q.limit_key) return best;
  *at = x + dir * tau;
  return tau;
}

void record(Query& q, double value, ContactKind kind, const PieceView& pc, int edge, int vertex,
            int robot_vertex, int robot_edge, Vec2 point) {
  q.best = value;
  q.best_cs = {1.0, 0.0};
  q.contact = pc.id;
  q.contact.kind = kind;
  q.contact.obstacle_edge = edge;
  q.contact.obstacle_vertex = vertex;
  q.contact.robot_vertex = robot_vertex;
  q.contact.robot_edge = robot_edge;
  q.contact.point_mm = point;
}

/// [lo2, hi2]: the squared distances to C that a segment's points take (from its nearest and
/// farthest squared distances), widened by the band margin.
void radius_band(double near2, double far2, double& lo2, double& hi2) {
  const double lo = std::sqrt(near2), hi = std::sqrt(far2);
  const double d = kBandMarginMm + 1e-12 * hi;
  const double l = std::max(0.0, lo - d), h = hi + d;
  lo2 = l * l;
  hi2 = h * h;
}

/// Robot vertex j against piece edge i.
void robot_vertex_vs_edge(Query& q, const PieceView& pc, int i, int j) {
  const Vec2 a = pc.vertex(i), b = pc.next_vertex(i), n = pc.normal(i);
  const Vec2 x = q.rv[j];
  bool skip = false;
  if (touches_at_start(x, a, b, n)) {
    const int c = pc.count;
    if (start_blocks(q, x, q.rrel[j], 1.0, a, b, n, pc.normal(i == 0 ? c - 1 : i - 1),
                     pc.normal(i + 1 == c ? 0 : i + 1))) {
      record(q, 0.0, ContactKind::robot_vertex_on_edge, pc, i, -1, j, -1, x);
      return;
    }
    skip = true;
  }
  Vec2 at, cs;
  const double hit =
      q.rotation ? rotation_hit(q, x, q.rrel[j], 1.0, a, b, q.rel(a), n, skip, q.best, &at, &cs)
                 : translation_hit(q, x, 1.0, a, b, n, skip, q.best, &at);
  if (hit < q.best) {
    record(q, hit, ContactKind::robot_vertex_on_edge, pc, i, -1, j, -1, at);
    q.best_cs = cs;
  }
}

/// Piece vertex i against every robot edge (the obstacle point moves the opposite way).
void obstacle_vertex_vs_robot(Query& q, const PieceView& pc, int i) {
  const Vec2 x = pc.vertex(i);
  const Vec2 p = q.rel(x);
  const int nr = q.nr;
  const double p2 = norm2(p);
  for (int j = 0; j < nr && q.best > 0; ++j) {
    if (q.bands && (p2 < q.edge_lo2[j] || p2 > q.edge_hi2[j])) continue;  // out of its band
    const int j1 = j + 1 == nr ? 0 : j + 1;
    const Vec2 a = q.rv[j], b = q.rv[j1], n = q.rn[j];
    bool skip = false;
    if (touches_at_start(x, a, b, n)) {
      if (start_blocks(q, x, p, -1.0, a, b, n, q.rn[j == 0 ? nr - 1 : j - 1], q.rn[j1])) {
        record(q, 0.0, ContactKind::obstacle_vertex_on_robot_edge, pc, -1, i, -1, j, x);
        return;
      }
      skip = true;
    }
    Vec2 at, cs;
    const double hit = q.rotation
                           ? rotation_hit(q, x, p, -1.0, a, b, q.rrel[j], n, skip, q.best, &at, &cs)
                           : translation_hit(q, x, -1.0, a, b, n, skip, q.best, &at);
    if (hit < q.best) {
      // The obstacle point stays where it is: the robot edge meets it there.
      record(q, hit, ContactKind::obstacle_vertex_on_robot_edge, pc, -1, i, -1, j, x);
      q.best_cs = cs;
    }
  }
}

/// Point in polygon (crossing number; either orientation, concave allowed).
bool inside_polygon(const Vec2* v, int count, Vec2 p) {
  bool in = false;
  for (int j = 0, k = count - 1; j < count; k = j++) {
    const Vec2 a = v[k], b = v[j];
    if ((a.y > p.y) != (b.y > p.y)) {
      const double x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
      if (p.x < x) in = !in;
    }
  }
  return in;
}

/// A start overlap: the first progress in [0, q.limit] (rad turning about C, mm translating)
/// from which a point inside a polygon (world vertices v, either orientation) at distance depth0
/// from its boundary lies deeper, the point at p = x - C moving with `sense` (+1: a robot vertex
/// in an obstacle piece, -1: an obstacle vertex in the robot, which moves the other way relative
/// to it). kInf when it never does. The first-order test at the start (overlap_analysis) passes a
/// vertex whose depth falls or holds at first and grows later: along an arc, or past a reflex
/// corner of a concave robot. The depth is continuous and equals depth0 only where the distance
/// to one of the polygon's edge lines or vertices does (sinusoids of the angle, polynomials of
/// the translation): between two consecutive such roots it stays on one side of depth0, which
/// the midpoint tells.
double first_deeper_progress(const Query& q, Vec2 p, double sense, const Vec2* v, int count,
                             double depth0) {
  constexpr int kMaxRoots = 4 * kMaxOverlapVertices;
  if (count > kMaxOverlapVertices) return 0.0;  // conservative: as if it deepened now
  const double s = q.spin * sense;
  const Vec2 pp = perp(p), dir = q.u * sense;
  // The polygon relative to C, once: the roots and every depth evaluation below use it.
  std::array<Vec2, kMaxOverlapVertices> rel;
  for (int i = 0; i < count; ++i) rel[i] = q.rel(v[i]);
  std::array<double, kMaxRoots> roots;
  int nroots = 0;
  const auto keep = [&](double at) {
    if (at > 0.0 && at < q.limit) roots[nroots++] = at;
  };
  // Rotation: a cos + b sin = k. Translation: the point is p + dir t; a line's distance is
  // linear in t (c1 t = k), a vertex's squared distance quadratic (t^2 + 2 b t = k).
  const auto sinusoid_roots = [&](double a, double b, double k) {
    const double r = std::hypot(a, b);
    if (!(r > 0.0) || std::abs(k) > r) return;
    const double base = std::atan2(b, a), d = std::acos(std::clamp(k / r, -1.0, 1.0));
    for (double phi : {base - d, base + d}) {
      phi = std::fmod(phi, kTwoPi);
      keep(phi < 0.0 ? phi + kTwoPi : phi);
    }
  };
  for (int i = 0; i < count; ++i) {
    const Vec2 a = rel[i], b = rel[i + 1 == count ? 0 : i + 1];
    const Vec2 d = b - a;
    const double len = norm(d);
    if (len > 0.0) {
      const Vec2 n{d.y / len, -d.x / len};  // either side: the root set is the same for +-n
      for (const double off : {-depth0, depth0}) {
        if (q.rotation) {
          sinusoid_roots(dot(n, p), s * dot(n, pp), dot(n, a) + off);
        } else if (dot(n, dir) != 0.0) {
          keep((dot(n, a) + off - dot(n, p)) / dot(n, dir));
        }
      }
    }
    if (q.rotation) {
      sinusoid_roots(-2.0 * dot(a, p), -2.0 * s * dot(a, pp),
                     depth0 * depth0 - norm2(p) - norm2(a));
    } else {
      const Vec2 e = p - a;
      const double bb = dot(e, dir), disc = bb * bb - (norm2(e) - depth0 * depth0);
      if (disc >= 0.0) {
        keep(-bb - std::sqrt(disc));
        keep(-bb + std::sqrt(disc));
      }
    }
  }
  std::sort(roots.begin(), roots.begin() + nroots);
  const auto deeper_at = [&](double at) {
    const Vec2 x = q.rotation ? p * std::cos(at) + pp * (s * std::sin(at)) : p + dir * at;
    if (!inside_polygon(rel.data(), count, x)) return false;
    double least2 = kInf;
    for (int i = 0, k = count - 1; i < count; k = i++) {
      least2 = std::min(least2, distance2_to_segment(x, rel[k], rel[i]));
    }
    return std::sqrt(least2) > depth0 + kDeeperMm;
  };
  // The roots only bracket: near a far-away centre (arcs of kilometres) acos loses the angle's
  // low digits, so the change of side is found again by bisection on the depth itself, from the
  // last midpoint that was not deeper.
  double from = 0.0, shallow = 0.0;
  for (int k = 0; k <= nroots; ++k) {
    const double to = k < nroots ? roots[k] : q.limit;
    if (to > from) {
      const double mid = 0.5 * (from + to);
      if (deeper_at(mid)) {
        double lo = shallow, hi = mid;
        for (int i = 0; i < 80 && hi - lo > 0.0; ++i) {
          const double m = 0.5 * (lo + hi);
          if (m <= lo || m >= hi) break;
          (deeper_at(m) ? hi : lo) = m;
        }
        return lo;
      }
      shallow = mid;
    }
    from = std::max(from, to);
  }
  return kInf;
}

/// Records a deepening found at `at` (first_deeper_progress), when earlier than the answer so
/// far.
void record_deeper(Query& q, double at, ContactKind kind, const PieceView& pc, int edge, int vertex,
                   int robot_vertex, int robot_edge, Vec2 point) {
  if (!std::isfinite(at)) return;
  // (at < q.limit <= 2 pi)
  const double key = q.rotation ? angle_key(std::sin(at), std::cos(at)) : at;
  if (!(key < q.best) || key > q.limit_key) return;
  record(q, key, kind, pc, edge, vertex, robot_vertex, robot_edge, point);
  if (q.rotation) q.best_cs = {std::cos(at), std::sin(at)};
}

/// Robot polygon rv and convex counter-clockwise piece v whose boundaries do not meet: is one
/// inside the other?
bool one_inside_other(const Vec2* rv, int nr, const Vec2* v, int count) {
  bool in = true;
  for (int i = 0; i < count && in; ++i) {
    in = cross(v[i + 1 == count ? 0 : i + 1] - v[i], rv[0] - v[i]) >= 0;
  }
  return in || inside_polygon(rv, nr, v[0]);
}

bool inside_robot(const Query& q, Vec2 p) { return inside_polygon(q.rv.v, q.nr, p); }

/// The start pose against one piece: overlapping (interiors meet by more than kTouchMm) or not,
/// and if so, whether the motion deepens the overlap (a vertex inside moves deeper at the start).
void overlap_analysis(Query& q, const PieceView& pc) {
  bool inside_vertex = false;
  const int c = pc.count;
  for (int j = 0; j < q.nr; ++j) {
    const Vec2 x = q.rv[j];
    double max_sd = -kInf;
    int nearest = 0;
    for (int i = 0; i < c; ++i) {
      const double sd = dot(x - pc.vertex(i), pc.normal(i));
      if (sd > max_sd) max_sd = sd, nearest = i;
    }
    if (max_sd >= -kTouchMm) continue;
    inside_vertex = true;
    // Depth = -max signed distance; it grows when the largest rate among the nearest edges is < 0.
    const Vec2 vel = q.velocity(q.rrel[j], 1.0);
    double rate = -kInf;
    for (int i = 0; i < c; ++i) {
      if (dot(x - pc.vertex(i), pc.normal(i)) >= max_sd - kTouchMm) {
        rate = std::max(rate, dot(vel, pc.normal(i)));
      }
    }
    if (rate < -kRateTol * norm(vel)) {
      q.deepens = true;
      record(q, 0.0, ContactKind::robot_vertex_inside, pc, nearest, -1, j, -1, x);
      return;
    }
    // Straight, a vertex in a convex piece never gets deeper once it does not at the start.
    if (q.rotation) {
      record_deeper(q, first_deeper_progress(q, q.rrel[j], 1.0, pc.v, c, -max_sd),
                    ContactKind::robot_vertex_inside, pc, nearest, -1, j, -1, x);
    }
  }
  for (int i = 0; i < c; ++i) {
    const Vec2 x = pc.vertex(i);
    if (!inside_robot(q, x)) continue;
    double min_d2 = kInf;
    int nearest = 0;
    for (int j = 0; j < q.nr; ++j) {
      const double d2 = distance2_to_segment(x, q.rv[j], q.rv[j + 1 == q.nr ? 0 : j + 1]);
      if (d2 < min_d2) min_d2 = d2, nearest = j;
    }
    const double min_d = std::sqrt(min_d2);
    if (min_d <= kTouchMm) continue;
    inside_vertex = true;
    // Depth = distance to the robot's boundary; it grows when the smallest rate among the
    // nearest edges is > 0 (the point moves away from the boundary, relative to the robot).
    const Vec2 vel = q.velocity(q.rel(x), -1.0);
    double rate = kInf;
    for (int j = 0; j < q.nr; ++j) {
      const Vec2 a = q.rv[j], b = q.rv[j + 1 == q.nr ? 0 : j + 1];
      const double d = std::sqrt(distance2_to_segment(x, a, b));
      if (d <= min_d + kTouchMm) {
        const Vec2 away = (x - closest_on_segment(x, a, b)) / d;
        rate = std::min(rate, dot(vel, away));
      }
    }
    if (rate > kRateTol * norm(vel)) {
      q.deepens = true;
      record(q, 0.0, ContactKind::obstacle_vertex_inside, pc, -1, i, -1, nearest, x);
      return;
    }
    record_deeper(q, first_deeper_progress(q, q.rel(x), -1.0, q.rv.v, q.nr, min_d),
                  ContactKind::obstacle_vertex_inside, pc, -1, i, -1, nearest, x);
  }
  if (inside_vertex) {
    q.overlap = true;
    return;
  }
  // No vertex inside either: edges crossing cleanly still overlap (a thin obstacle across the
  // robot). There is no vertex depth to watch; such an overlap never blocks by itself.
  for (int j = 0; j < q.nr; ++j) {
    const Vec2 a = q.rv[j], b = q.rv[j + 1 == q.nr ? 0 : j + 1];
    for (int i = 0; i < c; ++i) {
      const Vec2 s = pc.vertex(i), t = pc.next_vertex(i);
      const double o1 = geometry::orient(a, b, s), o2 = geometry::orient(a, b, t);
      const double o3 = geometry::orient(s, t, a), o4 = geometry::orient(s, t, b);
      if (!((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) ||
          !((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) {
        continue;
      }
      // A clean crossing: every end farther than kTouchMm from the other segment's line.
      const double la = norm(b - a), ls = norm(t - s), ta = kTouchMm * la, ts = kTouchMm * ls;
      if (std::abs(o1) > ta && std::abs(o2) > ta && std::abs(o3) > ts && std::abs(o4) > ts) {
        q.overlap = true;
        return;
      }
    }
  }
}

/// Step 2: can the robot, within its circumcircle about the fulcrum, reach edge a -> b anywhere
/// along the fulcrum's path? (The path comes within the radius of the edge: it enters the
/// edge's part of the expanded shape, from outside or from inside.)
bool edge_in_reach(const Query& q, Vec2 a, Vec2 b) {
  for (int k = 0; k < q.chords; ++k) {
    const double reach = q.reach_mm + q.sag[k];
    if (segment_distance2(q.cp[k], q.cp[k + 1], a, b) <= reach * reach) return true;
  }
  return false;
}

/// The same, with the chords in `chord_mask` only (the others are out of reach of the whole
/// piece) and a box test first: an edge whose box is apart from a chord's reach box by more than
/// the filter margin is farther than the reach, which the exact distance would find too.
bool edge_in_reach_boxed(const Query& q, unsigned chord_mask, Vec2 a, Vec2 b) {
  const Box edge{{std::min(a.x, b.x), std::min(a.y, b.y)},
                 {std::max(a.x, b.x), std::max(a.y, b.y)}};
  for (int k = 0; k < q.chords; ++k) {
    if ((chord_mask & (1u << k)) == 0 || !edge.intersects(q.reach_box[k])) continue;
    const double reach = q.reach_mm + q.sag[k];
    if (segment_distance2(q.cp[k], q.cp[k + 1], a, b) <= reach * reach) return true;
  }
  return false;
}

void check_piece(Query& q, const PieceView& pc) {
  if (q.prefilter && !pc.box.intersects(q.path_box)) return;  // step 1
  if (pc.piece_box.intersects(q.robot_box)) {
    overlap_analysis(q, pc);
    if (q.deepens) return;
  }
  if (q.best == 0) return;
  const int c = pc.count;
  unsigned chord_mask = 0;
  if (q.prefilter && q.fast_filters) {
    for (int k = 0; k < q.chords; ++k) {
      if (pc.piece_box.intersects(q.reach_box[k])) chord_mask |= 1u << k;
    }
  }
  const auto kept = [&](int i) {
    if (!q.prefilter) return true;
    return q.fast_filters ? edge_in_reach_boxed(q, chord_mask, pc.vertex(i), pc.next_vertex(i))
                          : edge_in_reach(q, pc.vertex(i), pc.next_vertex(i));
  };
  const bool keep_last = kept(c - 1);
  bool keep_prev = keep_last;
  for (int i = 0; i < c && q.best > 0; ++i) {
    const bool keep = i == c - 1 ? keep_last : kept(i);
    if (keep && q.bands) {
      const Vec2 arel = q.rel(pc.vertex(i)), brel = q.rel(pc.next_vertex(i));
      double lo2 = 0.0, hi2 = 0.0;
      radius_band(distance2_to_segment({0.0, 0.0}, arel, brel), std::max(norm2(arel), norm2(brel)),
                  lo2, hi2);
      for (int j = 0; j < q.nr && q.best > 0; ++j) {
        if (q.rho2[j] >= lo2 && q.rho2[j] <= hi2) robot_vertex_vs_edge(q, pc, i, j);  // step 3
      }
    } else if (keep) {
      for (int j = 0; j < q.nr && q.best > 0; ++j) robot_vertex_vs_edge(q, pc, i, j);  // step 3
    }
    if (keep || keep_prev) obstacle_vertex_vs_robot(q, pc, i);  // step 3, the other way
    keep_prev = keep;
  }
}

bool finite(double v) { return std::isfinite(v); }

CollisionResult finish(const Motion& motion, const Query& q, double max_progress,
                       double progress_per_unit) {
  CollisionResult r;
  r.start_overlap = q.overlap || q.deepens;
  if (q.deepens) {
    r.status = CollisionStatus::already_overlapping;
    r.contact = q.contact;
    return r;
  }
  if (q.best <= q.limit_key) {
    r.status = CollisionStatus::contact;
    double value = q.best;
    if (q.rotation) {
      value = q.best == 0 ? 0.0 : std::atan2(q.best_cs.y, q.best_cs.x);
      if (value < 0) value += kTwoPi;
      value = std::min(value, q.limit);
    }
    r.progress = std::min(value * progress_per_unit, max_progress);
    r.contact = q.contact;
  } else {
    r.status = CollisionStatus::free;
    r.progress = max_progress;
  }
  r.travel_mm = travel_mm(motion, r.progress);
  r.turn_rad = std::abs(heading_change_rad(motion, r.progress));
  return r;
}

}  // namespace

CollisionResult free_distance_along(const CollisionWorld& world, const Motion& motion,
                                    double max_progress, const QueryOptions& options) {
  CollisionResult invalid;
  invalid.status = CollisionStatus::invalid_motion;
  const geometry::Pose& pose = motion.start;
  if (!finite(pose.x_mm) || !finite(pose.y_mm) || !finite(pose.theta_rad) ||
      !finite(motion.curvature_per_mm) || !(max_progress >= 0) ||
      world.robot.size() > static_cast<std::size_t>(max_robot_vertices) || world.robot.size() < 3) {
    return invalid;
  }
  if (motion.kind == Motion::Kind::stationary) {
    CollisionResult r;
    r.status = CollisionStatus::stationary;
    return r;
  }
  Query q;
  q.prefilter = options.prefilter;
  q.fast_filters = options.fast_filters;
  q.F = pose.position();
  q.nr = static_cast<int>(world.robot.size());
  const double c = std::cos(pose.theta_rad), s = std::sin(pose.theta_rad);
  const Vec2 heading{c, s}, left{-s, c};
  const double sense = motion.direction < 0 ? -1.0 : 1.0;
  double progress_per_unit = 1.0;
  double radius_mm = 0.0;  // |R| of the fulcrum's circle (arcs)
  switch (motion.kind) {
    case Motion::Kind::straight:
      q.u = heading * sense;
      q.limit = max_progress;
      q.cp[0] = q.F;
      q.cp[1] = q.F + q.u * max_progress;
      break;
    case Motion::Kind::arc: {
      const double k = motion.curvature_per_mm;
      if (k == 0) return invalid;
      q.rotation = true;
      q.offset = left * (1.0 / k);
      q.spin = (k > 0) == (sense > 0) ? 1.0 : -1.0;
      radius_mm = 1.0 / std::abs(k);
      q.limit = std::min(max_progress * std::abs(k), kTwoPi);
      progress_per_unit = radius_mm;
      q.chords = std::clamp(static_cast<int>(std::ceil(q.limit / (0.5 * std::numbers::pi))), 1, 4);
      const double step_rad = q.limit / q.chords;
      const double half_sin = std::sin(0.25 * step_rad);
      q.cp[0] = q.F;
      for (int i = 1; i <= q.chords; ++i) {
        q.cp[i] = options.fast_filters
                      ? pose_after(motion, radius_mm * step_rad * i, heading).position()
                      : pose_after(motion, radius_mm * step_rad * i).position();
      }
      for (int i = 0; i < q.chords; ++i) q.sag[i] = 2.0 * radius_mm * half_sin * half_sin;
      break;
    }
    case Motion::Kind::turn_in_place:
      q.rotation = true;
      q.spin = sense;
      q.limit = std::min(max_progress, kTwoPi);
      q.cp[0] = q.cp[1] = q.F;
      break;
    case Motion::Kind::stationary:
      break;
  }
  q.limit_key = !q.rotation         ? q.limit
                : q.limit >= kTwoPi ? 4.0
                                    : angle_key(std::sin(q.limit), std::cos(q.limit));
  // Rounding of the chord points grows with a far-away centre.
  const double margin = kFilterMarginMm + 1e-15 * radius_mm;
  q.reach_mm = world.robot_radius_mm + margin;
  for (int i = 0; i < q.chords; ++i) {
    q.sag[i] += margin;
    q.path_box.add(q.cp[i]);
    q.path_box.add(q.cp[i + 1]);
  }
  double max_sag = 0;
  for (int i = 0; i < q.chords; ++i) {
    max_sag = std::max(max_sag, q.sag[i]);
    Box chord;
    chord.add(q.cp[i]);
    chord.add(q.cp[i + 1]);
    q.reach_box[i] = chord.inflated(q.reach_mm + q.sag[i] + kFilterMarginMm);
  }
  q.path_box = q.path_box.inflated(max_sag);

  for (int j = 0; j < q.nr; ++j) {
    const Vec2 v = world.robot[j];
    const Vec2 local{c * v.x - s * v.y, s * v.x + c * v.y};
    q.rv[j] = q.F + local;
    q.rrel[j] = local - q.offset;
  }
  for (int j = 0; j < q.nr; ++j) {
    const Vec2 d = q.rv[j + 1 == q.nr ? 0 : j + 1] - q.rv[j];
    q.rn[j] = Vec2{d.y, -d.x} / norm(d);
    q.robot_box.add(q.rv[j]);
  }
  q.robot_box = q.robot_box.inflated(kTouchMm);
  q.bands = q.rotation && options.fast_filters;
  if (q.bands) {
    for (int j = 0; j < q.nr; ++j) q.rho2[j] = norm2(q.rrel[j]);
    for (int j = 0; j < q.nr; ++j) {
      const int j1 = j + 1 == q.nr ? 0 : j + 1;
      radius_band(distance2_to_segment({0.0, 0.0}, q.rrel[j], q.rrel[j1]),
                  std::max(q.rho2[j], q.rho2[j1]), q.edge_lo2[j], q.edge_hi2[j]);
    }
  }

  for (std::size_t k = 0; k < world.pieces.size(); ++k) {
    const WorldPiece& wp = world.pieces[k];
    if (q.prefilter && !wp.box.intersects(q.path_box)) continue;  // step 1, before any set-up
    PieceView pc;
    pc.v = world.vertices.data() + wp.first;
    pc.n = world.normals.data() + wp.first;
    pc.count = static_cast<int>(wp.count);
    pc.box = wp.box;
    pc.piece_box = wp.piece_box;
    pc.id.world_piece = static_cast<int>(k);
    pc.id.obstacle = wp.obstacle;
    pc.id.piece = wp.piece;
    check_piece(q, pc);
    if (q.deepens) return finish(motion, q, max_progress, progress_per_unit);
  }
  for (std::size_t k = 0; k < options.moving.size(); ++k) {
    const auto poly = options.moving[k].polygon;
    if (poly.size() < 3) continue;
    PieceView pc;
    pc.v = poly.data();
    pc.count = static_cast<int>(poly.size());
    pc.piece_box = geometry::bounding_box(poly);
    pc.box = pc.piece_box.inflated(world.robot_radius_mm);
    pc.id.moving_obstacle = static_cast<int>(k);
    check_piece(q, pc);
    if (q.deepens) return finish(motion, q, max_progress, progress_per_unit);
  }
  return finish(motion, q, max_progress, progress_per_unit);
}

bool footprint_touches(const CollisionWorld& world, const geometry::Pose& pose,
                       std::span<const MovingObstacle> moving) {
  const int nr = static_cast<int>(world.robot.size());
  if (nr < 3 || nr > max_robot_vertices) return true;
  std::array<Vec2, max_robot_vertices> rv;
  for (int j = 0; j < nr; ++j) rv[j] = geometry::to_world(pose, world.robot[j]);
  const Vec2 f = pose.position();
  const auto touches = [&](const Vec2* v, int count) {
    for (int j = 0; j < nr; ++j) {
      const Vec2 a = rv[j], b = rv[j + 1 == nr ? 0 : j + 1];
      for (int i = 0; i < count; ++i) {
        if (segment_distance2(a, b, v[i], v[i + 1 == count ? 0 : i + 1]) == 0) return true;
      }
    }
    // No boundary contact: one inside the other, or apart.
    return one_inside_other(rv.data(), nr, v, count);
  };
  for (const WorldPiece& wp : world.pieces) {
    if (!wp.box.contains(f)) continue;
    if (touches(world.vertices.data() + wp.first, static_cast<int>(wp.count))) return true;
  }
  for (const MovingObstacle& m : moving) {
    if (m.polygon.size() < 3) continue;
    if (!geometry::bounding_box(m.polygon).inflated(world.robot_radius_mm).contains(f)) continue;
    if (touches(m.polygon.data(), static_cast<int>(m.polygon.size()))) return true;
  }
  return false;
}

double footprint_clearance_mm(const CollisionWorld& world, const geometry::Pose& pose,
                              double up_to_mm) {
  const int nr = static_cast<int>(world.robot.size());
  if (nr < 3 || nr > max_robot_vertices) return 0.0;
  std::array<Vec2, max_robot_vertices> rv;
  Box robot_box;
  for (int j = 0; j < nr; ++j) {
    rv[j] = geometry::to_world(pose, world.robot[j]);
    robot_box.add(rv[j]);
  }
  const Box reach = robot_box.inflated(up_to_mm);
  double least2 = up_to_mm * up_to_mm;
  for (const WorldPiece& wp : world.pieces) {
    if (!wp.piece_box.intersects(reach)) continue;
    const Vec2* v = world.vertices.data() + wp.first;
    const int count = static_cast<int>(wp.count);
    for (int j = 0; j < nr; ++j) {
      const Vec2 a = rv[j], b = rv[j + 1 == nr ? 0 : j + 1];
      for (int i = 0; i < count; ++i) {
        least2 = std::min(least2, segment_distance2(a, b, v[i], v[i + 1 == count ? 0 : i + 1]));
      }
    }
    // Apart boundaries: one inside the other, or apart (as footprint_touches).
    if (least2 == 0.0 || one_inside_other(rv.data(), nr, v, count)) return 0.0;
  }
  return std::sqrt(least2);
}

const char* to_string(CollisionStatus status) {
  switch (status) {
    case CollisionStatus::free:
      return "free";
    case CollisionStatus::contact:
      return "contact";
    case CollisionStatus::already_overlapping:
      return "already_overlapping";
    case CollisionStatus::stationary:
      return "stationary";
    case CollisionStatus::invalid_motion:
      return "invalid_motion";
  }
  return "?";
}

const char* to_string(ContactKind kind) {
  switch (kind) {
    case ContactKind::none:
      return "none";
    case ContactKind::robot_vertex_on_edge:
      return "robot_vertex_on_edge";
    case ContactKind::obstacle_vertex_on_robot_edge:
      return "obstacle_vertex_on_robot_edge";
    case ContactKind::robot_vertex_inside:
      return "robot_vertex_inside";
    case ContactKind::obstacle_vertex_inside:
      return "obstacle_vertex_inside";
  }
  return "?";
}

}  // namespace nav::collision
