#include "nav/planning/artefacts.hpp"

#include <cmath>
#include <cstdio>

#include "nav/core/error.hpp"
#include "nav/planning/goal_nav_function.hpp"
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

void check_nav_grid_size(const map::Table& table, double resolution_mm) {
  if (!(resolution_mm > 0.0) || !std::isfinite(resolution_mm)) {
    throw Error("the NF resolution must be a positive number of mm");
  }
  const double columns = std::ceil(table.width_mm / resolution_mm);
  const double rows = std::ceil(table.height_mm / resolution_mm);
  if (!(columns * rows <= kMaxNavGridCells)) {
    char what[200];
    std::snprintf(what, sizeof what,
                  "an NF grid at %g mm would have %.4g x %.4g cells, more than the %.0f allowed: "
                  "give a coarser resolution",
                  resolution_mm, columns, rows, kMaxNavGridCells);
    throw Error(what);
  }
}

void add_planning_artefacts(map::Bundle& bundle, const PlanningBuildOptions& options) {
  check_nav_grid_size(bundle.map.table, options.resolution_mm);
  if (!(options.corridor_mm >= 0.0)) throw Error("the corridor width must be >= 0");
  bundle.graphs.clear();
  bundle.nav_grids.clear();
  for (const map::ShapeGeometry& shape : bundle.shapes) {
    bundle.graphs.push_back(
        to_data(build_tangent_graph(circumscribed_polygons(shape)), shape.shape));
  }
  std::vector<geometry::Vec2> goals;
  for (const map::Goal& goal : bundle.map.goals) goals.push_back(goal.pose.position());
  const std::size_t jobs = bundle.shapes.size() * goals.size();
  std::size_t job = 0;
  GoalNavOptions nf;
  nf.resolution_mm = options.resolution_mm;
  nf.clearance_mm = options.clearance_mm;
  nf.corridor_mm = options.corridor_mm;
  for (const map::ShapeGeometry& shape : bundle.shapes) {
    if (goals.empty()) continue;
    // The corridor of each goal: round the paths to it from every named goal.
    const GoalNavFunctions maker(bundle, shape.shape, nf);
    for (const map::Goal& goal : bundle.map.goals) {
      std::function<void(double)> progress;
      if (options.progress) {
        progress = [&, job](double f) {
          options.progress((static_cast<double>(job) + f) / static_cast<double>(jobs));
        };
      }
      map::NavGrid grid = maker.make(goal.pose.position(), goals, progress);
      grid.goal = goal.name;
      bundle.nav_grids.push_back(std::move(grid));
      ++job;
    }
  }
  if (options.progress) options.progress(1.0);
}

}  // namespace nav::planning
