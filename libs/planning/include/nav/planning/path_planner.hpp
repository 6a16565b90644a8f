#pragma once
// Shortest paths at run time: start and goal are inserted into the tangent graph per query and
// A* (Euclidean heuristic, so it returns Dijkstra's shortest path) runs over it. Moving obstacles
// (opponents) are inserted for one query: graph edges entering them are skipped, their expanded
// polygons' vertices become temporary nodes. All buffers are allocated at construction; plan()
// and set_moving_obstacles() do not allocate within the limits of PlannerOptions.

#include <cstdint>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#include "nav/geometry/vec2.hpp"
#include "nav/planning/tangent_graph.hpp"

namespace nav::planning {

enum class PathStatus : int {
  found = 0,          ///< waypoints run from the start to the goal
  no_path = 1,        ///< the goal cannot be reached from the start (walls or moving obstacles)
  invalid_point = 2,  ///< the start or the goal is not a finite point
};
const char* to_string(PathStatus status);

struct PathResult {
  PathStatus status = PathStatus::no_path;
  double length_mm = std::numeric_limits<double>::infinity();
  /// Start first, goal last. Valid until the planner's next plan() call.
  std::span<const geometry::Vec2> waypoints;
  /// The start was inside an expanded polygon: waypoints[1] is the nearest point of the free
  /// space's boundary, reached by a straight move (counted in length_mm).
  bool start_moved = false;
  /// The goal was inside an expanded polygon: the path ends with a straight move from the
  /// nearest boundary point to it.
  bool goal_moved = false;
  explicit operator bool() const { return status == PathStatus::found; }
};

/// An opponent for the next queries, world frame, not expanded: a disc (polygon empty) or a
/// convex counter-clockwise polygon (at most PlannerOptions::max_moving_vertices / 2 vertices).
struct MovingObstacle {
  geometry::Vec2 center;
  double radius_mm = 0.0;
  std::span<const geometry::Vec2> polygon;
};

struct PlannerOptions {
  int max_moving_obstacles = 4;
  /// Vertices of one expanded moving obstacle's circumscribed polygon; when the overshoot
  /// below would need more, the polygon gets coarser (its overshoot grows).
  int max_moving_vertices = 64;
  double moving_overshoot_mm = 1.0;
};

class PathPlanner {
 public:
  /// `graph` must outlive the planner. robot_radius_mm expands moving obstacles (the radius the
  /// graph's polygons were expanded with).
  PathPlanner(const TangentGraph& graph, double robot_radius_mm,
              const PlannerOptions& options = {});

  /// Replaces the moving obstacles. Returns false (and keeps none) for more obstacles than
  /// max_moving_obstacles or a polygon with too many vertices.
  bool set_moving_obstacles(std::span<const MovingObstacle> obstacles);
  void clear_moving_obstacles();
  /// The expanded polygons of the current moving obstacles.
  int moving_polygon_count() const { return all_.size() - static_count_; }
  std::span<const geometry::Vec2> moving_polygon(int i) const {
    return all_.vertices(static_count_ + i);
  }

  PathResult plan(geometry::Vec2 start, geometry::Vec2 goal);

  /// The nearest point to p outside the interior of every polygon (static and moving), on the
  /// boundary of their union; p itself when it is outside. False when there is none.
  bool nearest_free_point(geometry::Vec2 p, geometry::Vec2& out) const;

  /// Every polygon the planner avoids: the graph's, then the moving ones.
  const ConvexSet& polygons() const { return all_; }

 private:
  void expand_node(int u);
  void relax(int from, int to, double length_mm);
  void relax_if_visible(int from, int to);
  bool add_moving_polygon(std::span<const geometry::Vec2> vertices);

  const TangentGraph* graph_;
  double robot_radius_mm_;
  PlannerOptions options_;
  ConvexSet all_;
  int static_count_ = 0;
  int static_nodes_ = 0;
  int moving_nodes_ = 0;
  int start_ = 0, goal_ = 0;  // node ids of this query

  // Per node (static, then moving, then start and goal).
  std::vector<geometry::Vec2> pos_, prev_, next_;
  std::vector<int> polygon_;
  std::vector<std::uint8_t> valid_, base_valid_, closed_;
  std::vector<double> g_;
  std::vector<int> parent_;
  std::vector<int> vertex_node_;  // per vertex of all_
  std::vector<std::pair<double, int>> heap_;
  std::vector<geometry::Vec2> scratch_polygon_, waypoints_;
  bool has_moving_ = false;
};

/// Geodesic distance from `point` to every node of the graph (+inf where unreachable): `point`
/// joins the nodes it sees, then Dijkstra. A point inside a polygon leaves it by the nearest
/// boundary point first. Offline helper (allocates); the NF build uses it for KnownDistance.
std::vector<double> node_distances(const TangentGraph& graph, geometry::Vec2 point);

/// nav-run's default for next_waypoint's switch_mm.
inline constexpr double kDefaultWaypointSwitch_mm = 150.0;

/// Waypoint switching along a path (start first): from index `current` (>= 1), the first
/// waypoint not yet within switch_mm of `position` (the last one at the most). The DWA ranking
/// steers to it; nav-run and nav-render's samples view both pick their target so.
inline std::size_t next_waypoint(std::span<const geometry::Vec2> waypoints, std::size_t current,
                                 geometry::Vec2 position, double switch_mm) {
  while (current + 1 < waypoints.size() &&
         geometry::distance(position, waypoints[current]) < switch_mm) {
    ++current;
  }
  return current;
}

}  // namespace nav::planning
