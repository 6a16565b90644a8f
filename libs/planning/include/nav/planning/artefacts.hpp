#pragma once
// The planning part of `nav-map build` and of loading a bundle: tangent graphs per robot shape
// and NF grids per goal x shape. Lives here rather than in nav::map_offline so that dependencies
// stay one-way (map <- planning); libs/cli calls it between build_bundle and write_bundle.

#include <functional>
#include <string>
#include <vector>

#include "nav/geometry/polygon.hpp"
#include "nav/map/bundle.hpp"
#include "nav/planning/tangent_graph.hpp"

namespace nav::planning {

/// Cells of one NF grid at most (4096 x 4096: a 4 m table at 1 mm), so that a resolution too
/// fine for the table is a clear error rather than gigabytes of memory.
inline constexpr double kMaxNavGridCells = 4096.0 * 4096.0;

struct PlanningBuildOptions {
  double resolution_mm = 10.0;  ///< NF cell size; nav::Error beyond kMaxNavGridCells cells
  /// > 0: each goal's NF only within this width around the tangent-graph paths to it from every
  /// other named goal; 0: the whole table.
  double corridor_mm = 0.0;
  /// Clearance of NF cells; < 0: each shape's circumcircle radius (its expansion radius).
  double clearance_mm = -1.0;
  /// Called with the fraction of the whole build done (0 ... 1).
  std::function<void(double)> progress;
};

/// Throws nav::Error unless resolution_mm is positive and an NF grid of the table at it has at
/// most kMaxNavGridCells cells: callers check before any expensive work.
void check_nav_grid_size(const map::Table& table, double resolution_mm);

/// Fills bundle.graphs (one per shape) and bundle.nav_grids (every goal x shape).
void add_planning_artefacts(map::Bundle& bundle, const PlanningBuildOptions& options = {});

/// The circumscribed polygons of a shape's expanded pieces, in piece order.
std::vector<geometry::Polygon> circumscribed_polygons(const map::ShapeGeometry& shape);
/// Every convex obstacle piece (borders included), not expanded.
std::vector<geometry::Polygon> obstacle_pieces(const map::Bundle& bundle);

/// The tangent graph of `shape` from the bundle (built on the spot when the bundle has none).
/// Throws nav::Error for an unknown shape.
TangentGraph load_tangent_graph(const map::Bundle& bundle, const std::string& shape);

}  // namespace nav::planning
