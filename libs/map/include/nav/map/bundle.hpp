#pragma once
// The artefact bundle: everything `nav-map build` precomputes, in one directory that nav-run,
// nav-render and nav-bench load. Reading it needs no CGAL and no YAML (runtime-safe).
// Layout and checks: docs/bundle-format.md.

#include <string>
#include <vector>

#include "nav/geometry/expansion.hpp"
#include "nav/geometry/polygon.hpp"
#include "nav/map/map.hpp"
#include "nav/map/planning_data.hpp"

namespace nav::map {

inline constexpr const char* kBundleFormat = "tablenav-bundle/1";

/// One obstacle with its convex pieces; the map's obstacles first, then the four table borders.
struct ObstacleGeometry {
  std::string name;
  bool border = false;
  geometry::Polygon polygon;              ///< counter-clockwise
  std::vector<geometry::Polygon> pieces;  ///< convex, counter-clockwise, their union is polygon
};

/// The obstacle set for one robot shape: every piece expanded by the shape's radius.
struct ExpandedPieceRef {
  int obstacle = 0;  ///< index into Bundle::obstacles
  int piece = 0;     ///< index into that obstacle's pieces
  geometry::ExpandedPiece expanded;
};

struct ShapeGeometry {
  std::string shape;       ///< robot shape name
  double radius_mm = 0.0;  ///< expansion radius: the shape's circumcircle radius about the fulcrum
  std::vector<ExpandedPieceRef> pieces;
};

struct BuildParameters {
  std::string decomposition = "keil-snoeyink";
  double max_overshoot_mm = 1.0;       ///< circumscribed polygons vs exact expanded shapes
  double border_thickness_mm = 500.0;  ///< table border obstacles
};

struct Bundle {
  std::string format = kBundleFormat;
  std::string tool_version;
  std::string source_map_path;    ///< as given to nav-map build
  std::string source_map_sha256;  ///< of the map file's bytes
  BuildParameters parameters;
  Map map;  ///< the validated map model (obstacle polygons normalised, circles as polygons)
  std::vector<ObstacleGeometry> obstacles;
  std::vector<ShapeGeometry> shapes;  ///< one per robot shape, in the map's order
  /// Planning artefacts (nav::planning::add_planning_artefacts); empty when not built.
  std::vector<GraphData> graphs;   ///< tangent graph per robot shape
  std::vector<NavGrid> nav_grids;  ///< NF grid per goal x shape

  const ShapeGeometry* find_shape(const std::string& name) const;
  const NavGrid* find_nav_grid(const std::string& goal, const std::string& shape) const;
};

struct BundleReadOptions {
  /// Refuse the bundle when the map file it was built from still exists at the recorded path
  /// and its bytes changed (a stale bundle on the development machine). On the robot, where the
  /// source map is usually absent, the check passes.
  bool check_source_map = true;
};

/// Loads and verifies a bundle directory: format version, every file's size and SHA-256, and the
/// source map. Throws nav::Error naming the file and what to do.
Bundle read_bundle(const std::string& dir, const BundleReadOptions& options = {});

struct BundleWriteOptions {
  /// Test hook: called after each file is written into the temporary directory; a throw there
  /// simulates a crash mid-build.
  void (*after_file)(const std::string& file_name) = nullptr;
};

/// Writes the bundle atomically: into a temporary sibling directory, then swapped into place, so
/// a failed or interrupted write leaves the previous bundle at `dir` intact. Refuses to replace a
/// directory that is not a bundle. Throws nav::Error on I/O failure.
void write_bundle(const Bundle& bundle, const std::string& dir,
                  const BundleWriteOptions& options = {});

}  // namespace nav::map
