#include "nav/geometry/expansion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>

#include "nav/core/error.hpp"
#include "nav/geometry/distance.hpp"

namespace nav::geometry {
namespace {

constexpr double pi = std::numbers::pi;

std::size_t next(std::size_t i, std::size_t n) { return i + 1 == n ? 0 : i + 1; }
std::size_t prev(std::size_t i, std::size_t n) { return i == 0 ? n - 1 : i - 1; }

bool finite(Vec2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }

/// Outward unit normal of the edge a -> b of a counter-clockwise polygon.
Vec2 outward_normal(Vec2 a, Vec2 b) {
  const Vec2 d = b - a;
  return Vec2{d.y, -d.x} / norm(d);
}

/// Counter-clockwise angle from unit vector u to unit vector w, in (-pi, pi].
double turn_rad(Vec2 u, Vec2 w) { return std::atan2(cross(u, w), dot(u, w)); }

/// The point at distance 1 from both lines through the origin with unit normals u and w (on
/// their outer sides): no trigonometry, and well conditioned as u and w approach each other.
Vec2 mitre(Vec2 u, Vec2 w) { return (u + w) / (1.0 + dot(u, w)); }

/// Drops vertices that stick out of the chord of their neighbours by at most tol_mm (collinear,
/// reflex by rounding, repeated) until no such vertex is left; keeps at least a triangle.
void remove_flat_vertices(Polygon& poly, double tol_mm) {
  bool changed = true;
  while (changed && poly.size() > 3) {
    changed = false;
    for (std::size_t i = 0; i < poly.size() && poly.size() > 3;) {
      const std::size_t n = poly.size();
      const Vec2 a = poly[prev(i, n)], v = poly[i], b = poly[next(i, n)];
      const double chord = distance(a, b);
      const bool flat = chord == 0 || orient(a, v, b) <= tol_mm * chord;
      if (flat) {
        poly.erase(poly.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
      } else {
        ++i;
      }
    }
  }
}

/// Number of tangent segments replacing an arc of sweep_rad so that the overshoot
/// r·(1/cos(sweep/2k) − 1) stays within max_overshoot_mm.
int sub_arc_count(double sweep_rad, double radius_mm, double max_overshoot_mm) {
  // Largest admissible half-angle acos(r / (r + d)), written with atan2 so it stays accurate
  // when d is tiny compared with r.
  const double half_max_rad =
      std::atan2(std::sqrt(max_overshoot_mm * (2.0 * radius_mm + max_overshoot_mm)), radius_mm);
  const double k_min = std::ceil(sweep_rad / (2.0 * half_max_rad));
  if (!(k_min <= max_circumscribed_vertices))
    return max_circumscribed_vertices + 1;  // caller rejects
  int k = std::max(1, static_cast<int>(k_min));
  while (radius_mm * (1.0 / std::cos(sweep_rad / (2.0 * k)) - 1.0) > max_overshoot_mm) ++k;
  return k;
}

[[noreturn]] void bad_piece(const std::string& what) { throw nav::Error("expand: " + what); }

}  // namespace

ExpandedPiece expand(std::span<const Vec2> piece, double radius_mm, double max_overshoot_mm) {
  const std::size_t n = piece.size();
  if (n < 3) bad_piece("a piece needs at least 3 vertices, got " + std::to_string(n));
  if (!std::isfinite(radius_mm) || radius_mm < 0) bad_piece("radius must be finite and >= 0");
  if (!std::isfinite(max_overshoot_mm) || max_overshoot_mm <= 0) {
    bad_piece("maximum overshoot must be finite and > 0");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!finite(piece[i])) bad_piece("vertex " + std::to_string(i) + " is not finite");
    if (piece[i] == piece[next(i, n)]) bad_piece("repeated vertex " + std::to_string(i));
  }
  // How far vertex v sticks out of the chord a -> b (> 0 convex, < 0 reflex).
  const auto bulge_mm = [](Vec2 a, Vec2 v, Vec2 b) { return orient(a, v, b) / distance(a, b); };
  for (std::size_t i = 0; i < n; ++i) {
    if (bulge_mm(piece[prev(i, n)], piece[i], piece[next(i, n)]) < -straight_tolerance_mm) {
      bad_piece("piece is not convex and counter-clockwise at vertex " + std::to_string(i));
    }
  }

  // Corners: the vertices left once straight ones are dropped, judged against the neighbouring
  // corners, repeated until stable (dropping a vertex changes its neighbours' chords).
  std::vector<bool> corner(n, true);
  std::size_t corners = n;
  const auto corner_after = [&](std::size_t i) {
    do i = next(i, n);
    while (!corner[i]);
    return i;
  };
  const auto corner_before = [&](std::size_t i) {
    do i = prev(i, n);
    while (!corner[i]);
    return i;
  };
  for (bool changed = true; changed && corners >= 3;) {
    changed = false;
    for (std::size_t i = 0; i < n && corners >= 3; ++i) {
      if (!corner[i]) continue;
      if (bulge_mm(piece[corner_before(i)], piece[i], piece[corner_after(i)]) <=
          straight_tolerance_mm) {
        corner[i] = false;
        --corners;
        changed = true;
      }
    }
  }
  if (corners < 3) bad_piece("piece is degenerate: its vertices lie on one line");

  ExpandedPiece out;
  out.piece.assign(piece.begin(), piece.end());
  out.radius_mm = radius_mm;

  // Each edge lies on the line of the run between two corners: one outward normal per run.
  std::vector<Vec2> line_normal(n);
  std::vector<Vec2> line_dir(n);  // unit direction of that run
  for (std::size_t i = 0; i < n; ++i) {
    if (!corner[i]) continue;
    const std::size_t j = corner_after(i);
    const Vec2 nrm = outward_normal(piece[i], piece[j]);
    for (std::size_t e = i; e != j; e = next(e, n)) {
      line_normal[e] = nrm;
      line_dir[e] = perp(nrm);
    }
  }

  // Arc sweep at each corner, from the normal of the run arriving to that of the run leaving.
  std::vector<double> sweep_rad(n, 0.0);
  double total_turn_rad = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!corner[i]) continue;
    sweep_rad[i] = turn_rad(line_normal[prev(i, n)], line_normal[i]);
    if (sweep_rad[i] >= pi || sweep_rad[i] <= -pi) {
      bad_piece("piece folds back at vertex " + std::to_string(i));
    }
    total_turn_rad += sweep_rad[i];
  }
  if (std::abs(total_turn_rad - 2.0 * pi) > 1e-6) {
    bad_piece("piece winds more than once; it is not a simple convex polygon");
  }

  // A corner can still turn by nothing in doubles (long runs); it then gets no arc and the two
  // lines meet at their intersection (the mitre point), so the segments still join.
  const auto has_arc = [&](std::size_t i) {
    return corner[i] && radius_mm > 0 && sweep_rad[i] > 0;
  };
  // Where the boundary arrives at and leaves each vertex. Each point is computed once, so the end
  // of one element is bit-for-bit the start of the next.
  std::vector<Vec2> arrive(n), leave(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 u = line_normal[prev(i, n)], w = line_normal[i];
    if (has_arc(i)) {
      arrive[i] = piece[i] + radius_mm * u;
      leave[i] = piece[i] + radius_mm * w;
    } else if (corner[i]) {
      arrive[i] = leave[i] = piece[i] + radius_mm * mitre(u, w);
    }
  }
  // Straight vertices: split the run's offset segment where they project onto its line, kept in
  // order along the run so that no segment runs backwards.
  for (std::size_t i = 0; i < n; ++i) {
    if (!corner[i]) continue;
    const std::size_t j = corner_after(i);
    const Vec2 start = piece[i], dir = line_dir[i], offset = radius_mm * line_normal[i];
    const double run_mm = dot(piece[j] - start, dir);
    double along_mm = 0.0;
    for (std::size_t v = next(i, n); v != j; v = next(v, n)) {
      along_mm = std::clamp(dot(piece[v] - start, dir), along_mm, run_mm);
      arrive[v] = leave[v] = (start + along_mm * dir) + offset;
    }
  }

  out.elements.reserve(2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    if (has_arc(i)) {
      const Vec2 u = line_normal[prev(i, n)];
      ExpandedElement arc;
      arc.kind = ExpandedElement::Kind::arc;
      arc.a = arrive[i];
      arc.b = leave[i];
      arc.normal = u;
      arc.center = piece[i];
      arc.radius_mm = radius_mm;
      arc.start_angle_rad = std::atan2(u.y, u.x);
      arc.sweep_rad = sweep_rad[i];
      arc.source = static_cast<int>(i);
      out.elements.push_back(arc);
    }
    ExpandedElement seg;
    seg.kind = ExpandedElement::Kind::segment;
    seg.a = leave[i];
    seg.b = arrive[next(i, n)];
    seg.normal = line_normal[i];
    seg.radius_mm = radius_mm;
    seg.source = static_cast<int>(i);
    out.elements.push_back(seg);
  }

  // Circumscribed polygon: the tangent lines at the ends of the sub-arcs. The tangents at an arc's
  // ends are the offset lines of its two runs, so the segments lie on polygon edges and each
  // sub-arc contributes one vertex, where its two tangents meet.
  Polygon& poly = out.circumscribed;
  std::vector<int> sub_arcs(n, 0);
  long total_sub_arcs = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!corner[i] || sweep_rad[i] <= 0) continue;  // no turn: the chord covers it
    sub_arcs[i] = sub_arc_count(sweep_rad[i], radius_mm, max_overshoot_mm);
    total_sub_arcs += sub_arcs[i];
  }
  if (total_sub_arcs > max_circumscribed_vertices) {
    bad_piece("maximum overshoot too small for the radius: the circumscribed polygon would need " +
              std::to_string(total_sub_arcs) + " vertices");
  }
  poly.reserve(static_cast<std::size_t>(total_sub_arcs));
  for (std::size_t i = 0; i < n; ++i) {
    const int k = sub_arcs[i];
    if (k == 0) continue;
    const Vec2 u = line_normal[prev(i, n)], w = line_normal[i];
    if (k == 1) {
      poly.push_back(piece[i] + radius_mm * mitre(u, w));
      continue;
    }
    const double step_rad = sweep_rad[i] / k;
    const double reach_mm = radius_mm / std::cos(0.5 * step_rad);
    for (int j = 0; j < k; ++j) {
      poly.push_back(piece[i] + reach_mm * rotated(u, (j + 0.5) * step_rad));
    }
  }
  // Rounding-level tolerance: drops vertices that only rounding keeps off their neighbours' chord
  // (corners that barely turn) but none that carries shape.
  const Box piece_box = bounding_box(piece);
  const double extent_mm = std::max({std::abs(piece_box.min.x), std::abs(piece_box.min.y),
                                     std::abs(piece_box.max.x), std::abs(piece_box.max.y)});
  remove_flat_vertices(poly,
                       8.0 * std::numeric_limits<double>::epsilon() * (extent_mm + radius_mm));

  out.box = piece_box.inflated(radius_mm);
  return out;
}

bool inside_expanded(const ExpandedPiece& e, Vec2 p) {
  if (!e.box.contains(p)) return false;
  // The shape is the intersection of the segments' offset half-planes, less the corner regions
  // beyond the arcs; a corner region lies in its vertex's wedge, where the vertex is the nearest
  // point of the piece.
  const double r2 = e.radius_mm * e.radius_mm;
  for (const ExpandedElement& el : e.elements) {
    if (el.kind == ExpandedElement::Kind::segment) {
      if (dot(p - el.a, el.normal) > 0) return false;
    } else {
      const Vec2 q = p - el.center;
      if (cross(el.normal, q) > 0 && cross(q, el.b - el.center) > 0 && norm2(q) > r2) return false;
    }
  }
  return true;
}

double distance_to_piece(std::span<const Vec2> piece, Vec2 p) {
  const std::size_t n = piece.size();
  bool inside = true;
  double best2 = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = piece[i], b = piece[next(i, n)];
    if (orient(a, b, p) < 0) inside = false;
    best2 = std::min(best2, distance2_to_segment(p, a, b));
  }
  return inside ? 0.0 : std::sqrt(best2);
}

double circumscribed_overshoot(const ExpandedPiece& e) {
  double worst_mm = 0.0;
  for (Vec2 v : e.circumscribed) {
    worst_mm = std::max(worst_mm, distance_to_piece(e.piece, v) - e.radius_mm);
  }
  return worst_mm;
}

std::string find_expansion_defect(const ExpandedPiece& e, double tol_mm) {
  std::ostringstream why;
  const std::size_t n = e.piece.size();
  const double r = e.radius_mm;
  if (n < 3) return "piece has fewer than 3 vertices";
  if (e.elements.empty()) return "no elements";

  // Distance from p to edge i, which must be r for every point the edge is the source of.
  const auto off_edge_mm = [&](Vec2 p, std::size_t i) {
    return std::abs(distance_to_segment(p, e.piece[i], e.piece[next(i, n)]) - r);
  };
  std::vector<Vec2> samples;
  std::size_t next_segment = 0;
  for (std::size_t k = 0; k < e.elements.size(); ++k) {
    const ExpandedElement& el = e.elements[k];
    const ExpandedElement& after = e.elements[next(k, e.elements.size())];
    if (distance(el.b, after.a) > tol_mm) {
      why << "element " << k << " does not join the next one";
      return why.str();
    }
    if (el.source < 0 || static_cast<std::size_t>(el.source) >= n || el.radius_mm != r) {
      why << "element " << k << " has source " << el.source << " out of range or a wrong radius";
      return why.str();
    }
    const std::size_t s = static_cast<std::size_t>(el.source);
    if (el.kind == ExpandedElement::Kind::segment) {
      // Segments come one per edge, in edge order, at distance r from their edge, forwards.
      if (s != next_segment++) {
        why << "segment " << k << " has source " << s << ", expected edge " << next_segment - 1;
        return why.str();
      }
      const Vec2 mid = (el.a + el.b) * 0.5;
      if (off_edge_mm(el.a, s) > tol_mm || off_edge_mm(el.b, s) > tol_mm ||
          off_edge_mm(mid, s) > tol_mm || std::abs(norm(el.normal) - 1) > 1e-12 ||
          dot(el.b - el.a, perp(el.normal)) < -tol_mm) {
        why << "segment " << k << " is not the offset of edge " << s;
        return why.str();
      }
      for (int j = 0; j <= 8; ++j) samples.push_back(el.a + (el.b - el.a) * (j / 8.0));
    } else {
      if (s != next_segment || !(el.center == e.piece[s])) {
        why << "arc " << k << " is not about vertex " << next_segment;
        return why.str();
      }
      // Compared as points: at a tiny radius, directions recovered from them would be noise.
      if (!(r > 0 && el.sweep_rad > 0 && el.sweep_rad < std::numbers::pi) ||
          std::abs(norm(el.normal) - 1) > 1e-12 ||
          distance(rotated(Vec2{1, 0}, el.start_angle_rad), el.normal) > 1e-12 ||
          distance(el.center + r * el.normal, el.a) > tol_mm ||
          distance(el.center + r * rotated(el.normal, el.sweep_rad), el.b) > tol_mm ||
          off_edge_mm(el.a, prev(s, n)) > tol_mm || off_edge_mm(el.b, s) > tol_mm) {
        why << "arc " << k << " does not join edges " << prev(s, n) << " and " << s;
        return why.str();
      }
      for (int j = 0; j <= 8; ++j) {
        samples.push_back(el.center + r * rotated(el.normal, el.sweep_rad * (j / 8.0)));
      }
    }
  }
  if (next_segment != n) return "not one segment per edge";
  for (std::size_t j = 0; j < samples.size(); ++j) {
    if (std::abs(distance_to_piece(e.piece, samples[j]) - r) > tol_mm) {
      why << "boundary sample " << j << " is not at distance " << r << " from the piece";
      return why.str();
    }
  }

  const Polygon& c = e.circumscribed;
  const std::size_t m = c.size();
  if (m < 3) return "circumscribed polygon has fewer than 3 vertices";
  for (std::size_t i = 0; i < m; ++i) {
    if (!(orient(c[prev(i, m)], c[i], c[next(i, m)]) > 0)) {
      why << "circumscribed polygon is not strictly convex ccw at vertex " << i;
      return why.str();
    }
  }
  if (!(signed_area(c) > 0)) return "circumscribed polygon is not counter-clockwise";
  for (std::size_t i = 0; i < m; ++i) {
    const Vec2 a = c[i], b = c[next(i, m)];
    const double len = distance(a, b);
    for (std::size_t j = 0; j < samples.size(); ++j) {
      if (orient(a, b, samples[j]) / len < -tol_mm) {
        why << "boundary sample " << j << " is outside circumscribed edge " << i;
        return why.str();
      }
    }
  }
  const Box want = bounding_box(e.piece).inflated(r);
  if (!(e.box.min == want.min && e.box.max == want.max)) return "box is not the piece box + r";
  return {};
}

std::array<Polygon, 4> table_border_obstacles(double width_mm, double height_mm,
                                              double thickness_mm) {
  const double w = width_mm, h = height_mm, t = thickness_mm;
  if (!(w > 0 && h > 0 && t > 0 && std::isfinite(w) && std::isfinite(h) && std::isfinite(t))) {
    throw nav::Error("table_border_obstacles: sizes must be finite and > 0");
  }
  // Below and above span the corners, left and right only the table's height: a frame of
  // four rectangles that touch but do not overlap.
  return {{
      {{-t, -t}, {w + t, -t}, {w + t, 0}, {-t, 0}},
      {{w, 0}, {w + t, 0}, {w + t, h}, {w, h}},
      {{-t, h}, {w + t, h}, {w + t, h + t}, {-t, h + t}},
      {{-t, 0}, {0, 0}, {0, h}, {-t, h}},
  }};
}

double expansion_radius(std::span<const Vec2> robot_shape) {
  return max_vertex_distance(robot_shape, Vec2{0, 0});
}

std::vector<ExpandedPiece> expand_obstacles(std::span<const Polygon> convex_ccw_pieces,
                                            double table_width_mm, double table_height_mm,
                                            double radius_mm, double max_overshoot_mm,
                                            double border_thickness_mm) {
  std::vector<ExpandedPiece> out;
  out.reserve(convex_ccw_pieces.size() + 4);
  for (const Polygon& piece : convex_ccw_pieces) {
    out.push_back(expand(piece, radius_mm, max_overshoot_mm));
  }
  for (const Polygon& border :
       table_border_obstacles(table_width_mm, table_height_mm, border_thickness_mm)) {
    out.push_back(expand(border, radius_mm, max_overshoot_mm));
  }
  return out;
}

}  // namespace nav::geometry
