#include "nav/collision/world.hpp"

#include <algorithm>

#include "nav/core/error.hpp"
#include "nav/geometry/polygon.hpp"

namespace nav::collision {

using geometry::Vec2;

CollisionWorld make_collision_world(std::span<const Vec2> robot_ccw,
                                    std::span<const map::ExpandedPieceRef> pieces,
                                    const std::string& shape) {
  if (robot_ccw.size() < 3 || robot_ccw.size() > static_cast<std::size_t>(max_robot_vertices)) {
    throw Error("collision world: robot shape '" + shape + "' needs 3 to " +
                std::to_string(max_robot_vertices) + " vertices, has " +
                std::to_string(robot_ccw.size()));
  }
  if (geometry::signed_area(robot_ccw) <= 0) {
    throw Error("collision world: robot shape '" + shape + "' is not counter-clockwise");
  }
  CollisionWorld w;
  w.shape = shape;
  w.robot.assign(robot_ccw.begin(), robot_ccw.end());
  w.robot_radius_mm = geometry::max_vertex_distance(robot_ccw);
  std::size_t total = 0;
  for (const auto& p : pieces) total += p.expanded.piece.size();
  w.vertices.reserve(total);
  w.normals.reserve(total);
  w.pieces.reserve(pieces.size());
  for (const auto& p : pieces) {
    const geometry::ExpandedPiece& e = p.expanded;
    // The expanded box is the piece's box grown by the expansion radius; step 1 relies on that
    // radius covering the robot.
    if (e.radius_mm < w.robot_radius_mm * (1 - 1e-12)) {
      throw Error("collision world: obstacle " + std::to_string(p.obstacle) + " piece " +
                  std::to_string(p.piece) + " is expanded by " + std::to_string(e.radius_mm) +
                  " mm, less than the circumradius " + std::to_string(w.robot_radius_mm) +
                  " mm of robot shape '" + shape + "'");
    }
    const std::size_t n = e.piece.size();
    WorldPiece wp;
    wp.box = e.box;
    wp.piece_box = geometry::bounding_box(e.piece);
    wp.first = static_cast<std::uint32_t>(w.vertices.size());
    wp.count = static_cast<std::uint32_t>(n);
    wp.obstacle = p.obstacle;
    wp.piece = p.piece;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 a = e.piece[i], b = e.piece[i + 1 == n ? 0 : i + 1];
      const Vec2 d = b - a;
      w.vertices.push_back(a);
      w.normals.push_back(Vec2{d.y, -d.x} / geometry::norm(d));
    }
    w.pieces.push_back(wp);
  }
  return w;
}

CollisionWorld make_collision_world(const map::Bundle& bundle, const std::string& shape) {
  const map::RobotShape* robot = bundle.map.robot.find_shape(shape);
  const map::ShapeGeometry* geometry = bundle.find_shape(shape);
  if (robot == nullptr || geometry == nullptr) {
    throw Error("collision world: the bundle has no robot shape '" + shape + "'");
  }
  return make_collision_world(robot->polygon, geometry->pieces, shape);
}

CollisionWorld make_collision_world(const map::Bundle& bundle, const std::string& shape,
                                    double margin_mm) {
  if (!(margin_mm > 0.0)) return make_collision_world(bundle, shape);
  const map::RobotShape* robot = bundle.map.robot.find_shape(shape);
  const map::ShapeGeometry* geometry = bundle.find_shape(shape);
  if (robot == nullptr || geometry == nullptr) {
    throw Error("collision world: the bundle has no robot shape '" + shape + "'");
  }
  const geometry::Polygon grown = geometry::offset_polygon(robot->polygon, margin_mm);
  const double radius_mm = geometry::max_vertex_distance(grown);
  std::vector<map::ExpandedPieceRef> pieces = geometry->pieces;
  for (map::ExpandedPieceRef& p : pieces) {
    p.expanded.radius_mm = radius_mm;
    p.expanded.box = geometry::bounding_box(p.expanded.piece).inflated(radius_mm);
  }
  return make_collision_world(grown, pieces, shape);
}

}  // namespace nav::collision
