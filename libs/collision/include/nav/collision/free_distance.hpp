#pragma once
// The three-step collision check (Maróti et al., Section III.C): how far the robot polygon can
// follow a motion before it first touches an obstacle, and what it touches. Conventions
// (docs/collision.md): touching counts as contact; a contact present at the start blocks only
// when the motion keeps or deepens it; a robot already overlapping an obstacle may make the
// motions that do not deepen the overlap.

#include <cstdint>
#include <span>

#include "nav/collision/motion.hpp"
#include "nav/collision/world.hpp"
#include "nav/geometry/vec2.hpp"

namespace nav::collision {

enum class CollisionStatus : std::uint8_t {
  free = 0,                 ///< nothing is touched within the requested maximum
  contact = 1,              ///< the robot touches an obstacle after `progress`
  already_overlapping = 2,  ///< the start pose overlaps an obstacle and this motion deepens it
  stationary = 3,           ///< the motion does not move the robot (both wheel speeds zero)
  invalid_motion = 4,       ///< non-finite pose or curvature, or a negative or NaN maximum
};
const char* to_string(CollisionStatus status);

enum class ContactKind : std::uint8_t {
  none = 0,                           ///< nothing stopped the motion
  robot_vertex_on_edge = 1,           ///< a robot vertex reaches an obstacle edge
  obstacle_vertex_on_robot_edge = 2,  ///< an obstacle vertex reaches a robot edge
  robot_vertex_inside = 3,            ///< (overlap) a robot vertex inside moves deeper
  obstacle_vertex_inside = 4,         ///< (overlap) an obstacle vertex inside the robot goes deeper
};
const char* to_string(ContactKind kind);

/// What stopped the motion. Indices are -1 when they do not apply.
struct Contact {
  ContactKind kind = ContactKind::none;
  int world_piece = -1;      ///< index into CollisionWorld::pieces (-1: a moving obstacle)
  int obstacle = -1;         ///< index into Bundle::obstacles (-1: a moving obstacle)
  int piece = -1;            ///< index into that obstacle's pieces
  int moving_obstacle = -1;  ///< index into QueryOptions::moving
  int obstacle_edge = -1;    ///< edge i (vertex i -> i + 1) of the piece: kinds 1 and 3
  int obstacle_vertex = -1;  ///< vertex of the piece: kinds 2 and 4
  int robot_vertex = -1;     ///< kinds 1 and 3
  int robot_edge = -1;       ///< edge j (vertex j -> j + 1) of the robot shape: kinds 2 and 4
  geometry::Vec2 point_mm;   ///< world point where they meet, at the moment of contact
};

/// An obstacle known only at query time (an opponent): convex, counter-clockwise, world frame,
/// standing still during the query. The caller owns the vertices.
struct MovingObstacle {
  std::span<const geometry::Vec2> polygon;
};

struct QueryOptions {
  std::span<const MovingObstacle> moving{};  ///< extra obstacles for this query only
  /// Steps 1 and 2 (boxes, then the edges the fulcrum's path comes near). false checks every
  /// edge of every piece exactly: the same answer, slower (reference timing and tests).
  bool prefilter = true;
  /// Step 2 with box pre-tests (a piece's box, then an edge's, against each chord's reach) before
  /// the exact segment distance, and the chord points from one sine-cosine pair each. false: the
  /// plain step 2, the same answer, slower (reference timing and tests).
  bool fast_filters = true;
};

struct CollisionResult {
  CollisionStatus status = CollisionStatus::free;
  /// How far the motion is free: mm of fulcrum travel, or rad of rotation when turning in place;
  /// the requested maximum when free, 0 when already_overlapping, stationary or invalid_motion.
  double progress = 0.0;
  double travel_mm = 0.0;  ///< fulcrum arc length up to `progress` (0 when turning in place)
  double turn_rad = 0.0;   ///< absolute heading change up to `progress`
  /// The start pose overlaps an obstacle (dead-reckoning drift). With free or contact the motion
  /// does not deepen it (it backs out or slides); `contact` then names what else stops it.
  bool start_overlap = false;
  Contact contact;
};

/// Free progress along `motion` up to max_progress (mm, or rad when turning in place; turns are
/// searched over one revolution at most, so a free one is free for any maximum). Never throws,
/// never allocates; plain double arithmetic.
CollisionResult free_distance_along(const CollisionWorld& world, const Motion& motion,
                                    double max_progress, const QueryOptions& options = {});

/// True when the robot polygon at `pose` touches or overlaps an obstacle (closed sets, double
/// arithmetic; boxes first). A footprint test such as costmap planners sample along a path.
bool footprint_touches(const CollisionWorld& world, const geometry::Pose& pose,
                       std::span<const MovingObstacle> moving = {});

/// The distance (mm) from the robot polygon at `pose` to the nearest piece of the world, at most
/// up_to_mm (farther pieces are not looked at; up_to_mm when none is nearer); 0 when touching or
/// overlapping. Double arithmetic, no allocation.
double footprint_clearance_mm(const CollisionWorld& world, const geometry::Pose& pose,
                              double up_to_mm);

}  // namespace nav::collision
