#pragma once
// Checking a map's declared symmetry (map.hpp's Symmetry): every obstacle that is not listed as
// one-sided has a mirror image among the obstacles that are not listed (itself allowed, e.g. a
// T centred on the axis). The loader runs it, so a map whose symmetry does not hold is refused by
// every tool (nav-map check reports it, nav-map build does not bundle it). Plain doubles, no CGAL.

#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "nav/geometry/polygon.hpp"
#include "nav/map/map.hpp"

namespace nav::map {

/// A vertex (a circle's centre, its radius) matches its mirror image within this distance.
inline constexpr double kSymmetryTolerance_mm = 0.5;
/// A failure names the nearest obstacle of the same kind when it misses by less than this.
inline constexpr double kSymmetryNearMiss_mm = 50.0;

/// How far apart two counter-clockwise polygons are as cyclic vertex sequences: the largest
/// vertex distance at the best choice of starting vertex; infinity when the vertex counts differ.
double cyclic_vertex_distance_mm(const geometry::Polygon& a, const geometry::Polygon& b);

/// The obstacle's mirror image: polygon vertices mirrored and put back counter-clockwise
/// (mirroring reverses the orientation), circle centre mirrored, name and location kept.
Obstacle mirror_obstacle(const Obstacle& obstacle, const Symmetry& symmetry);

/// How far `candidate` is from being the mirror image `image` (from mirror_obstacle): for two
/// circles the larger of the centre distance and the radius difference, for two polygons
/// cyclic_vertex_distance_mm; infinity for a circle against a polygon.
double mirror_mismatch_mm(const Obstacle& image, const Obstacle& candidate);

struct SymmetryCheck {
  std::vector<std::pair<int, int>> pairs;  ///< obstacle indices (i < j), each the other's image
  std::vector<int> on_axis;                ///< obstacles that are their own mirror image
  std::optional<int> unmatched;            ///< the first obstacle without a mirror image
  std::string problem;  ///< why `unmatched` fails, with where its image would be; empty when ok
  bool holds() const { return !unmatched.has_value(); }
};

/// A goal pose matches a mirrored pose when its position is within kSymmetryTolerance_mm and
/// its heading within this.
inline constexpr double kMirrorGoalHeadingTolerance_rad = 1e-6;

/// The goal whose pose is `goal`'s mirror image under `map.symmetry`, nullptr when there is none
/// (or the map declares no symmetry). For the other side: that goal's precomputed planning
/// artefacts (its NF grids) serve the mirrored pose. May return `goal` itself (on the axis).
const Goal* find_mirror_goal(const Map& map, const Goal& goal);

/// Checks `map.symmetry` (which must be set) against the obstacles. Goals are not checked:
/// nav-run mirrors goal poses itself.
SymmetryCheck check_symmetry(const Map& map);

}  // namespace nav::map
