#pragma once
// Navigation-function grids (the NF of GDWA/RHC): the geodesic distance from every cell centre to
// a goal through free cells, solved with the Fast Marching Method (first-order upwind eikonal
// update on the 4-neighbour stencil). The front is advanced through a ring of buckets half a cell
// wide instead of a binary heap; cells taken slightly out of order are corrected by re-queuing
// them (label correcting), so the result is the exact FMM solution at bucket-queue speed.
// Grids are float32, +inf where unreachable. Reading them (nav_value) is runtime code.

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "nav/geometry/polygon.hpp"
#include "nav/map/planning_data.hpp"

namespace nav::planning {

/// Which cells are free: those whose centre is farther than clearance_mm from every piece.
struct FreeMask {
  geometry::Vec2 origin_mm;
  double resolution_mm = 10.0;
  int width = 0, height = 0;
  double clearance_mm = 0.0;
  std::vector<std::uint8_t> free;  ///< free[iy * width + ix], 1 = free

  geometry::Vec2 center(int ix, int iy) const {
    return origin_mm + geometry::Vec2{(ix + 0.5) * resolution_mm, (iy + 0.5) * resolution_mm};
  }
};

/// Grid over the table [0, width] x [0, height] (cells of resolution_mm, the last ones may
/// stand out of the table); pieces are the convex obstacle pieces (not expanded) including the
/// table borders.
FreeMask make_free_mask(double table_width_mm, double table_height_mm,
                        std::span<const geometry::Polygon> pieces, double clearance_mm,
                        double resolution_mm);

/// A point whose geodesic distance to the goal is known exactly (a tangent-graph node, from a
/// Dijkstra at the goal). Obstacle corners are secondary point sources of the distance field,
/// where finite differences err most; cells next to a source that see it start from
/// distance_mm + their straight distance to it (an upper bound the march may still lower).
struct KnownDistance {
  geometry::Vec2 point;
  double distance_mm = 0.0;
};

struct NavFunctionOptions {
  /// > 0: only cells within corridor_mm / 2 of one of corridor_paths are computed (others +inf).
  double corridor_mm = 0.0;
  std::span<const std::vector<geometry::Vec2>> corridor_paths;
  std::span<const KnownDistance> known;
  /// Called now and then with the fraction of free cells done (0 ... 1).
  std::function<void(double)> progress;
};

/// The NF of `goal`. A goal in a blocked cell (inside an expanded obstacle, or between cells) is
/// reached from the free cells nearest to it: they start at their straight distance to the goal.
map::NavGrid compute_nav_function(const FreeMask& mask, geometry::Vec2 goal,
                                  const NavFunctionOptions& options = {});

/// The NF at p: bilinear interpolation between the four surrounding cell centres; where some of
/// them are +inf, the weighted mean of the finite ones; +inf when all are (or p is off the grid).
double nav_value(const map::NavGrid& grid, geometry::Vec2 p);

}  // namespace nav::planning
