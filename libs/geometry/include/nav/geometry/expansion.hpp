#pragma once
// Expansion of convex obstacle pieces by the robot's radius (the Minkowski sum with a disc):
// the exact boundary as offset segments and circular arcs, each remembering the source edge or
// vertex it comes from (step 2 of the collision check maps crossed elements back to them), a
// circumscribed polygon (tangent graph, navigation grids) and the exact bounding box (step 1).
// Plain double arithmetic: this is runtime code.

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "nav/geometry/box.hpp"
#include "nav/geometry/polygon.hpp"
#include "nav/geometry/vec2.hpp"

namespace nav::geometry {

/// An input vertex that lies within this distance of the line through its neighbours (on
/// either side) counts as straight: collinear input, whose doubles put it a rounding error off
/// the line, possibly on the reflex side. Straight vertices get no arc, and the offset segments
/// of their two edges lie on one line (that of the edge without the vertex), split where the
/// vertex projects onto it. The exact shape is then the one of the piece without its straight
/// vertices, at most this far from the piece's own.
inline constexpr double straight_tolerance_mm = 1e-10;

/// expand() rejects an overshoot so small against the radius that the circumscribed polygon
/// would need more vertices than this.
inline constexpr int max_circumscribed_vertices = 100000;

struct ExpandedElement {
  enum class Kind : std::uint8_t {
    segment = 0,  ///< the source edge moved outwards by the radius
    arc = 1,      ///< a circular arc about a source vertex
  };
  Kind kind = Kind::segment;
  /// Start and end in counter-clockwise boundary order. The end of one element is bit-for-bit the
  /// start of the next.
  Vec2 a, b;
  /// Segment: outward unit normal of its line (of the source edge, or of the straight run of
  /// edges it belongs to). Arc: unit direction from the centre to a.
  Vec2 normal;
  /// Arc: its centre, the source vertex. Unused for segments.
  Vec2 center;
  /// The expansion radius (the arc's radius; also the segment's distance from its edge).
  double radius_mm = 0.0;
  /// Arc: start direction from the centre (std::atan2 of `normal`, in [-pi, pi]) and
  /// counter-clockwise sweep, 0 < sweep_rad < pi, so a point q of the circle is on the arc when
  /// cross(a - center, q - center) >= 0 and cross(q - center, b - center) >= 0.
  double start_angle_rad = 0.0;
  double sweep_rad = 0.0;
  /// Segment: index i of the source edge piece[i] -> piece[i + 1]. Arc: index i of the source
  /// vertex piece[i], where edges i - 1 and i meet.
  int source = 0;
};

struct ExpandedPiece {
  Polygon piece;  ///< the convex counter-clockwise source piece, as given
  double radius_mm = 0.0;
  /// The exact boundary, counter-clockwise: arc at v0, edge 0, arc at v1, edge 1, ... Every edge
  /// has exactly one segment, so segment k's source is edge k (segments of edges that meet at a
  /// straight vertex may be very short, even of length 0). Arcs are left out at straight
  /// vertices and for radius 0 (then the segments are the piece's edges).
  std::vector<ExpandedElement> elements;
  /// Convex counter-clockwise polygon containing the exact shape, no farther than the requested
  /// overshoot from it; no collinear or repeated vertices.
  Polygon circumscribed;
  /// The exact shape's axis-aligned bounding box: the piece's box inflated by the radius.
  Box box;
};

/// Expands a convex counter-clockwise piece (at least 3 vertices, finite, no repeated vertices,
/// straight vertices allowed) by radius_mm >= 0. The circumscribed polygon replaces each arc of
/// sweep phi by k tangent segments, the smallest k with r·(1/cos(phi/2k) − 1) <= max_overshoot_mm.
/// Throws nav::Error for input that breaks these conditions (a vertex more than
/// straight_tolerance_mm on the reflex side, a clockwise or multiply wound polygon ...).
ExpandedPiece expand(std::span<const Vec2> convex_ccw_piece, double radius_mm,
                     double max_overshoot_mm = 1.0);

/// distance(p, piece) <= radius: the box, then the offset lines of the segments and the discs of
/// the arcs whose wedge holds p; O(elements), no square roots or trigonometry.
bool inside_expanded(const ExpandedPiece& expanded, Vec2 p);

/// Euclidean distance from p to a convex counter-clockwise piece; 0 inside and on it.
double distance_to_piece(std::span<const Vec2> convex_ccw_piece, Vec2 p);

/// Largest distance from the circumscribed polygon to the exact shape: the real overshoot.
/// (Distance to a convex set is convex, so the maximum is at a polygon vertex.)
double circumscribed_overshoot(const ExpandedPiece& expanded);

/// The first defect found in an expansion ("" when there is none): elements not at distance r from
/// the piece or not joined, wrong sources, a circumscribed polygon that is not convex and ccw or
/// does not contain the elements, a wrong box. tol_mm is the allowed error of computed points.
std::string find_expansion_defect(const ExpandedPiece& expanded, double tol_mm = 1e-9);

/// The four table borders as obstacles, in the order below (y < 0), right (x > w), above (y > h),
/// left (x < 0): counter-clockwise rectangles that touch the table [0,w]x[0,h] from outside,
/// tile the frame of width thickness_mm around it without overlapping, and are thick enough that
/// no robot fits beyond them.
std::array<Polygon, 4> table_border_obstacles(double width_mm, double height_mm,
                                              double thickness_mm = 500.0);

/// The default expansion radius of a robot shape given in the robot frame: its circumcircle radius
/// about the fulcrum (the origin).
double expansion_radius(std::span<const Vec2> robot_shape);

/// One obstacle set for one robot shape: every convex piece, then the four table borders, expanded
/// by radius_mm.
std::vector<ExpandedPiece> expand_obstacles(std::span<const Polygon> convex_ccw_pieces,
                                            double table_width_mm, double table_height_mm,
                                            double radius_mm, double max_overshoot_mm = 1.0,
                                            double border_thickness_mm = 500.0);

}  // namespace nav::geometry
