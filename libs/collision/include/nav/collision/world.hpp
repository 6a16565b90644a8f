#pragma once
// The collision check's runtime structure: one robot shape and the bundle's convex obstacle
// pieces in flat arrays (vertices and outward edge normals of all pieces back to back, one box
// per piece), built once, so a query walks contiguous memory and allocates nothing.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "nav/geometry/box.hpp"
#include "nav/geometry/vec2.hpp"
#include "nav/map/bundle.hpp"

namespace nav::collision {

/// Robot shapes with more vertices are rejected (the query keeps them in fixed-size arrays).
inline constexpr int max_robot_vertices = 64;

struct WorldPiece {
  /// Box of the piece expanded by the expansion radius (>= the robot's circumradius): the
  /// fulcrum must enter it before the robot can touch the piece (step 1).
  geometry::Box box;
  geometry::Box piece_box;    ///< box of the piece itself (start-overlap analysis)
  std::uint32_t first = 0;    ///< index of the piece's first vertex in CollisionWorld::vertices
  std::uint32_t count = 0;    ///< its number of vertices (= edges); edge i runs vertex i -> i + 1
  std::int32_t obstacle = 0;  ///< index into Bundle::obstacles
  std::int32_t piece = 0;     ///< index into that obstacle's pieces
};

struct CollisionWorld {
  std::string shape;                  ///< robot shape name
  std::vector<geometry::Vec2> robot;  ///< robot frame (fulcrum at the origin), counter-clockwise
  double robot_radius_mm = 0.0;       ///< largest distance from the fulcrum to a robot vertex
  std::vector<WorldPiece> pieces;
  std::vector<geometry::Vec2> vertices;  ///< every piece's vertices, counter-clockwise
  std::vector<geometry::Vec2> normals;   ///< outward unit normal of the edge starting at vertex i
};

/// The world for one robot shape of a bundle (its obstacles, borders included, expanded for that
/// shape). Throws nav::Error when the bundle has no such shape, the shape has more than
/// max_robot_vertices vertices, or its expansion radius is smaller than its circumradius.
CollisionWorld make_collision_world(const map::Bundle& bundle, const std::string& shape);

/// nav-run's default safety margin (mm): the robot outline the controller checks is grown by it,
/// a buffer for what the arc model leaves out (acceleration within a cycle, latency, slip).
inline constexpr double kDefaultSafetyMargin_mm = 10.0;

/// The world the controller checks: the shape's outline grown by margin_mm (offset_polygon),
/// against the bundle's convex pieces with their boxes grown by the grown outline's
/// circumradius (the only part of the expansion the check reads). margin_mm <= 0 is the exact
/// outline, make_collision_world(bundle, shape). nav-run, nav-bench and nav-render's samples
/// view all build their world here, so the picture shows what the robot checks.
CollisionWorld make_collision_world(const map::Bundle& bundle, const std::string& shape,
                                    double margin_mm);

/// The same from parts: a counter-clockwise robot polygon (robot frame) and expanded convex
/// pieces (their radius must be >= the robot's circumradius). For tests and custom fields.
CollisionWorld make_collision_world(std::span<const geometry::Vec2> robot_ccw,
                                    std::span<const map::ExpandedPieceRef> pieces,
                                    const std::string& shape = "custom");

}  // namespace nav::collision
