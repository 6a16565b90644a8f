#pragma once
// A set of convex counter-clockwise polygons (the circumscribed expanded obstacles) laid out for
// fast visibility tests, and the one definition of "enters" the planner uses everywhere:
//
//   a segment ENTERS a polygon when some point of it lies deeper than kEnterTolerance_mm inside
//   every edge line, i.e. in the polygon's interior. Touching the boundary, passing through a
//   vertex or running along a side is not entering.
//
// Plain doubles, no allocation after construction (runtime code).

#include <span>
#include <vector>

#include "nav/geometry/box.hpp"
#include "nav/geometry/polygon.hpp"
#include "nav/geometry/vec2.hpp"

namespace nav::planning {

/// Depth below which a point counts as on the boundary rather than inside (mm). Well above the
/// rounding error of table-sized coordinates (~1e-12 mm), far below anything physical.
inline constexpr double kEnterTolerance_mm = 1e-7;

/// A view of one polygon of a ConvexSet: vertices, outward unit edge normals and edge offsets
/// (edge i runs from vertex i to i+1; a point p is at depth offset[i] - dot(normal[i], p) behind
/// it, > 0 inside).
struct ConvexView {
  std::span<const geometry::Vec2> vertices;
  std::span<const geometry::Vec2> normals;
  std::span<const double> offsets;
  geometry::Box box;
};

/// True when the segment ab enters the polygon's interior (definition above).
bool segment_enters(const ConvexView& polygon, geometry::Vec2 a, geometry::Vec2 b);
/// True when p lies in the polygon's interior (deeper than kEnterTolerance_mm).
bool point_inside(const ConvexView& polygon, geometry::Vec2 p);
/// The open parameter interval (t0, t1) of a + t (b - a) where the depth exceeds depth_mm, clipped
/// to [0, 1]; false when empty. depth_mm = kEnterTolerance_mm gives the interior; a negative
/// depth_mm a slightly grown polygon (exit points that are certainly outside).
bool inside_interval(const ConvexView& polygon, geometry::Vec2 a, geometry::Vec2 b, double& t0,
                     double& t1, double depth_mm = kEnterTolerance_mm);

class ConvexSet {
 public:
  ConvexSet() = default;
  /// Polygons must be convex, counter-clockwise, without repeated vertices.
  explicit ConvexSet(std::span<const geometry::Polygon> polygons);

  /// Reserves room for `polygons` more polygons with `vertices` vertices in all, so that add()
  /// and truncate() up to that size do not allocate (moving obstacles per query).
  void reserve(int polygons, int vertices);
  /// Appends a polygon; returns its index.
  int add(std::span<const geometry::Vec2> convex_ccw);
  /// Drops every polygon from index `count` on.
  void truncate(int count);

  int size() const { return static_cast<int>(boxes_.size()); }
  int vertex_count() const { return static_cast<int>(vertices_.size()); }
  ConvexView view(int i) const;
  std::span<const geometry::Vec2> vertices(int i) const;
  const geometry::Box& box(int i) const { return boxes_[static_cast<std::size_t>(i)]; }
  /// Index of polygon i's first vertex in the concatenation of all vertices.
  int first_vertex(int i) const { return starts_[static_cast<std::size_t>(i)]; }

  /// True when the segment enters any polygon except skip_a and skip_b (pass -1 for none).
  bool segment_enters_any(geometry::Vec2 a, geometry::Vec2 b, int skip_a = -1,
                          int skip_b = -1) const;
  /// True when the segment enters a polygon with index in [first, last).
  bool segment_enters_range(geometry::Vec2 a, geometry::Vec2 b, int first, int last) const;
  /// True when p is inside any polygon except `skip`.
  bool point_inside_any(geometry::Vec2 p, int skip = -1) const;

 private:
  std::vector<geometry::Vec2> vertices_;
  std::vector<geometry::Vec2> normals_;
  std::vector<double> offsets_;
  std::vector<int> starts_{0};
  std::vector<geometry::Box> boxes_;
};

}  // namespace nav::planning
