#pragma once
// The navigation function of one goal for one robot shape, made the one way every user makes
// it — nav-map build for the named goals, nav-run for a goal given by coordinates, nav-bench,
// the benchmarks and the tests: fast marching over the shape's free mask (cells farther than the
// circumcircle radius from every obstacle piece), seeded with the tangent-graph nodes at their
// graph distance to the goal (so the march is exact where the graph is), optionally only within
// a corridor round the tangent-graph paths that lead to the goal.

#include <functional>
#include <span>
#include <string>
#include <vector>

#include "nav/map/bundle.hpp"
#include "nav/planning/nav_function.hpp"
#include "nav/planning/path_planner.hpp"
#include "nav/planning/tangent_graph.hpp"

namespace nav::planning {

/// Every tangent-graph node with its graph distance to `goal` (+inf where unreachable): the
/// secondary sources of the march.
std::vector<KnownDistance> graph_seeds(const TangentGraph& graph, geometry::Vec2 goal);

struct GoalNavOptions {
  double resolution_mm = 10.0;  ///< NF cell size
  /// Clearance of NF cells; < 0: the shape's circumcircle radius (its expansion radius).
  double clearance_mm = -1.0;
  /// > 0: cells only within this width round the tangent-graph paths to the goal from the
  /// given starts (and round the goal itself); 0, or no path from any start: the whole table.
  double corridor_mm = 0.0;
};

/// What every NF of one shape shares (free mask, tangent graph, planner), built once.
class GoalNavFunctions {
 public:
  /// Throws nav::Error for an unknown shape or a non-positive resolution.
  GoalNavFunctions(const map::Bundle& bundle, const std::string& shape,
                   const GoalNavOptions& options = {});

  /// The NF of `goal` (grid.goal left empty, grid.shape set). `corridor_from`: the starts whose
  /// tangent-graph paths to the goal make the corridor (used only when corridor_mm > 0).
  /// `progress` is called now and then with the fraction done (0 ... 1).
  map::NavGrid make(geometry::Vec2 goal, std::span<const geometry::Vec2> corridor_from = {},
                    const std::function<void(double)>& progress = {}) const;

  const TangentGraph& graph() const { return graph_; }
  const FreeMask& mask() const { return mask_; }

 private:
  std::string shape_;
  GoalNavOptions options_;
  TangentGraph graph_;
  FreeMask mask_;
  double radius_mm_ = 0.0;
};

/// One NF, building what it needs on the spot (GoalNavFunctions for many goals of one shape).
map::NavGrid goal_nav_function(const map::Bundle& bundle, const std::string& shape,
                               geometry::Vec2 goal,
                               std::span<const geometry::Vec2> corridor_from = {},
                               const GoalNavOptions& options = {});

}  // namespace nav::planning
