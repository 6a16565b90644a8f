#pragma once
// Convex decomposition of simple polygons (part of nav::geometry_exact, offline only).
//
// The default method is a minimum decomposition by diagonals (Keil & Snoeyink 2002, "On the time
// bound for convex decomposition of simple polygons"), with every orientation and visibility
// decision taken by exact predicates. CGAL's optimal partition (Greene) and Hertel-Mehlhorn are
// kept as references.
//
// Collinear vertices (180° angles) in the input are kept: a piece is convex when it has no right
// turn, so a piece may carry vertices with a straight angle. The partition is conforming: every
// input vertex on a piece's boundary is a vertex of that piece, pieces meet edge to edge, and
// piece vertices are input vertices (no Steiner points). A diagonal may start or end at a
// collinear input vertex when that saves a piece.

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "nav/geometry/polygon.hpp"
#include "nav/geometry/vec2.hpp"

namespace nav::geometry {

enum class DecompositionMethod {
  keil_snoeyink = 0,    ///< minimum number of pieces, exact predicates (the default)
  cgal_optimal = 1,     ///< CGAL::optimal_convex_partition_2 (Greene, O(n^4)); reference only
  hertel_mehlhorn = 2,  ///< CGAL::approx_convex_partition_2, at most 4x the minimum; reference
};

/// "keil-snoeyink", "cgal-optimal", "hertel-mehlhorn" (the --decomposition option values).
const char* to_string(DecompositionMethod method);
std::optional<DecompositionMethod> parse_decomposition_method(std::string_view name);

/// Pieces of a simple polygon (either orientation in; every piece out is convex and
/// counter-clockwise, vertices are vertices of the input). A convex input returns itself (ccw).
/// Throws nav::Error when the input has fewer than 3 vertices, non-finite coordinates, or is not
/// simple. The reference methods return whatever CGAL returns (not checked).
std::vector<Polygon> decompose_convex(
    std::span<const Vec2> simple_polygon,
    DecompositionMethod method = DecompositionMethod::keil_snoeyink);

struct PartitionCheck {
  bool valid = false;
  std::string problem;  ///< human-readable reason when not valid, empty otherwise
  explicit operator bool() const { return valid; }
};

/// Exact check: each piece convex (ccw, no right turn, simple, positive area) with vertices that
/// are polygon vertices, each piece inside the polygon, the pieces' interiors pairwise disjoint,
/// and the pieces' total area equal to the polygon's (compared exactly), so their union is the
/// polygon. The polygon may have either orientation.
PartitionCheck check_convex_partition(std::span<const Vec2> polygon,
                                      const std::vector<Polygon>& pieces);

}  // namespace nav::geometry
