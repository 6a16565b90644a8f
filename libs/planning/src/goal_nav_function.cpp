#include "nav/planning/goal_nav_function.hpp"

#include <cmath>

#include "nav/core/error.hpp"
#include "nav/planning/artefacts.hpp"

namespace nav::planning {

std::vector<KnownDistance> graph_seeds(const TangentGraph& graph, geometry::Vec2 goal) {
  const std::vector<double> d = node_distances(graph, goal);
  std::vector<KnownDistance> known;
  known.reserve(d.size());
  for (std::size_t k = 0; k < d.size(); ++k) known.push_back({graph.nodes[k].position, d[k]});
  return known;
}

GoalNavFunctions::GoalNavFunctions(const map::Bundle& bundle, const std::string& shape,
                                   const GoalNavOptions& options)
    : shape_(shape), options_(options), graph_(load_tangent_graph(bundle, shape)) {
  check_nav_grid_size(bundle.map.table, options.resolution_mm);
  if (!(options.corridor_mm >= 0.0)) throw Error("the NF corridor width must be >= 0 mm");
  radius_mm_ = bundle.find_shape(shape)->radius_mm;  // load_tangent_graph checked the shape
  const double clearance = options.clearance_mm >= 0.0 ? options.clearance_mm : radius_mm_;
  mask_ = make_free_mask(bundle.map.table.width_mm, bundle.map.table.height_mm,
                         obstacle_pieces(bundle), clearance, options.resolution_mm);
}

map::NavGrid GoalNavFunctions::make(geometry::Vec2 goal,
                                    std::span<const geometry::Vec2> corridor_from,
                                    const std::function<void(double)>& progress) const {
  std::vector<std::vector<geometry::Vec2>> paths;
  if (options_.corridor_mm > 0.0) {
    PathPlanner planner(graph_, radius_mm_);
    for (const geometry::Vec2 from : corridor_from) {
      const PathResult r = planner.plan(from, goal);
      if (r) paths.emplace_back(r.waypoints.begin(), r.waypoints.end());
    }
  }
  // No path from any start: no corridor either (the whole table), rather than an NF that
  // knows only the goal's surroundings.
  const bool corridor = !paths.empty();
  if (corridor) paths.push_back({goal});
  const std::vector<KnownDistance> known = graph_seeds(graph_, goal);
  NavFunctionOptions nf;
  nf.known = known;
  nf.corridor_mm = corridor ? options_.corridor_mm : 0.0;
  nf.corridor_paths = paths;
  nf.progress = progress;
  map::NavGrid grid = compute_nav_function(mask_, goal, nf);
  grid.shape = shape_;
  return grid;
}

map::NavGrid goal_nav_function(const map::Bundle& bundle, const std::string& shape,
                               geometry::Vec2 goal, std::span<const geometry::Vec2> corridor_from,
                               const GoalNavOptions& options) {
  return GoalNavFunctions(bundle, shape, options).make(goal, corridor_from);
}

}  // namespace nav::planning
