#include "nav/run/clearance.hpp"

#include <algorithm>
#include <limits>

#include "nav/geometry/box.hpp"
#include "nav/geometry/distance.hpp"
#include "nav/geometry/polygon.hpp"

namespace nav::run {

double true_clearance_mm(const collision::CollisionWorld& w, const geometry::Pose& pose,
                         const OpponentDiscs& opponents) {
  geometry::Vec2 robot[collision::max_robot_vertices];
  const std::size_t n = w.robot.size();
  geometry::Box box;
  for (std::size_t i = 0; i < n; ++i) {
    robot[i] = geometry::to_world(pose, w.robot[i]);
    box.add(robot[i]);
  }
  const std::span<const geometry::Vec2> outline(robot, n);
  double best = std::numeric_limits<double>::infinity();
  const geometry::Box near = box.inflated(300.0);
  for (const collision::WorldPiece& p : w.pieces) {
    const std::span<const geometry::Vec2> piece(w.vertices.data() + p.first, p.count);
    if (!near.intersects(geometry::bounding_box(piece))) continue;
    best = std::min(best, geometry::polygon_distance(outline, piece));
  }
  // The opponents as the discs they are (their 16-gons circumscribe them: up to 3 mm larger,
  // which ended soak runs as collisions the exact check did not find).
  for (std::size_t i = 0; i < opponents.size(); ++i) {
    const geometry::Vec2 c = opponents.center(i);
    const double gap_mm =
        geometry::locate(outline, c) == geometry::Side::outside
            ? std::max(0.0, geometry::distance_to_boundary(outline, c) - opponents.radius(i))
            : 0.0;
    best = std::min(best, gap_mm);
  }
  return best;
}

}  // namespace nav::run
