#include "nav/planning/artefacts.hpp"

#include <cmath>
#include <cstdio>

#include "nav/core/error.hpp"
#include "nav/planning/nav_function.hpp"
#include "nav/planning/path_planner.hpp"

namespace nav::planning {

std::vector<geometry::Polygon> circumscribed_polygons(const map::ShapeGeometry& shape) {
  std::vector<geometry::Polygon> out;
  out.reserve(shape.pieces.size());
  for (const auto& p : shape.pieces) out.push_back(p.expanded.circumscribed);
  return out;
}

std::vector<geometry::Polygon> obstacle_pieces(const map::Bundle& bundle) {
  std::vector<geometry::Polygon> out;
  for (const auto& o : bundle.obstacles) out.insert(out.end(), o.pieces.begin(), o.pieces.end());
  return out;
}

TangentGraph load_tangent_graph(const map::Bundle& bundle, const std::string& shape) {
  const map::ShapeGeometry* s = bundle.find_shape(shape);
  if (s == nullptr) throw Error("the bundle has no robot shape '" + shape + "'");
  const auto polygons = circumscribed_polygons(*s);
  for (const map::GraphData& g : bundle.graphs) {
    if (g.shape == shape) return from_data(polygons, g);
  }
  return build_tangent_graph(polygons);
}

void add_planning_artefacts(map::Bundle& bundle, const PlanningBuildOptions& options) {
  if (!(options.resolution_mm > 0.0)) throw Error("the NF resolution must be positive");
  if (!(options.corridor_mm >= 0.0)) throw Error("the corridor width must be >= 0");
  const double columns = std::ceil(bundle.map.table.width_mm / options.resolution_mm);
  const double rows = std::ceil(bundle.map.table.height_mm / options.resolution_mm);
  if (!(columns * rows <= kMaxNavGridCells)) {
    char what[200];
    std::snprintf(what, sizeof what,
                  "an NF grid at %g mm would have %.4g x %.4g cells, more than the %.0f allowed: "
                  "give a coarser resolution",
                  options.resolution_mm, columns, rows, kMaxNavGridCells);
    throw Error(what);
  }
  bundle.graphs.clear();
  bundle.nav_grids.clear();
  const auto pieces = obstacle_pieces(bundle);
  const std::size_t jobs = bundle.shapes.size() * bundle.map.goals.size();
  std::size_t job = 0;
  for (const map::ShapeGeometry& shape : bundle.shapes) {
    const TangentGraph graph = build_tangent_graph(circumscribed_polygons(shape));
    bundle.graphs.push_back(to_data(graph, shape.shape));
    if (bundle.map.goals.empty()) continue;
    const double clearance = options.clearance_mm >= 0.0 ? options.clearance_mm : shape.radius_mm;
    const FreeMask mask = make_free_mask(bundle.map.table.width_mm, bundle.map.table.height_mm,
                                         pieces, clearance, options.resolution_mm);
    PathPlanner planner(graph, shape.radius_mm);
    for (const map::Goal& goal : bundle.map.goals) {
      std::vector<std::vector<geometry::Vec2>> paths;
      if (options.corridor_mm > 0.0) {
        for (const map::Goal& other : bundle.map.goals) {
          const PathResult r = planner.plan(other.pose.position(), goal.pose.position());
          if (r) paths.emplace_back(r.waypoints.begin(), r.waypoints.end());
        }
        paths.push_back({goal.pose.position()});
      }
      const std::vector<double> d = node_distances(graph, goal.pose.position());
      std::vector<KnownDistance> known;
      for (int k = 0; k < graph.node_count(); ++k) {
        known.push_back(
            {graph.nodes[static_cast<std::size_t>(k)].position, d[static_cast<std::size_t>(k)]});
      }
      NavFunctionOptions nf;
      nf.known = known;
      nf.corridor_mm = options.corridor_mm;
      nf.corridor_paths = paths;
      if (options.progress) {
        nf.progress = [&, job](double f) {
          options.progress((static_cast<double>(job) + f) / static_cast<double>(jobs));
        };
      }
      map::NavGrid grid = compute_nav_function(mask, goal.pose.position(), nf);
      grid.goal = goal.name;
      grid.shape = shape.shape;
      bundle.nav_grids.push_back(std::move(grid));
      ++job;
    }
  }
  if (options.progress) options.progress(1.0);
}

}  // namespace nav::planning
