#pragma once
// Planning artefacts as stored in the bundle (plain data; nav::planning builds and uses them):
// the tangent graph of each robot shape and the navigation-function grids per goal and shape.
// Layout on disk: docs/bundle-format.md and docs/planning.md.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "nav/geometry/vec2.hpp"

namespace nav::map {

/// The tangent graph of one robot shape over the circumscribed polygons of its expanded pieces.
struct GraphData {
  std::string shape;
  /// Node k is vertex nodes[k][1] of the circumscribed polygon of piece nodes[k][0] (indices into
  /// ShapeGeometry::pieces of the same shape).
  std::vector<std::array<int, 2>> nodes;
  /// Undirected edges between node indices; the length is the Euclidean distance.
  std::vector<std::array<int, 2>> edges;
};

/// A navigation-function grid: geodesic distance to a goal through free cells, mm, +inf where
/// unreachable (and in blocked cells). values[iy * width + ix] is the cell whose centre is
/// origin_mm + ((ix + 0.5), (iy + 0.5)) * resolution_mm.
struct NavGrid {
  std::string goal;
  std::string shape;
  geometry::Vec2 origin_mm;  ///< world position of the outer corner of cell (0, 0)
  double resolution_mm = 10.0;
  int width = 0;   ///< cells along x
  int height = 0;  ///< cells along y
  double clearance_mm =
      0.0;  ///< a cell is free when its centre is farther than this from every piece
  double corridor_mm = 0.0;  ///< corridor width around tangent-graph paths; 0: the whole table
  std::vector<float> values;

  float at(int ix, int iy) const {
    return values[static_cast<std::size_t>(iy) * static_cast<std::size_t>(width) +
                  static_cast<std::size_t>(ix)];
  }
};

/// NumPy .npy (format 1.0, '<f4', C order, shape (height, width)) of the grid's values.
std::string encode_npy(const NavGrid& grid);
/// Parses .npy bytes into grid.values, checking magic, version, dtype, order and that the
/// shape is (grid.height, grid.width). Returns "" or what is wrong.
std::string decode_npy(const std::string& bytes, NavGrid& grid);

}  // namespace nav::map
