#pragma once
// The tangent graph (Section V of the paper) of one robot shape, over the circumscribed polygons
// of its expanded obstacle pieces:
//   nodes: polygon vertices not inside another polygon;
//   edges: (a) polygon sides that enter no polygon, (b) segments between vertices of different
//          polygons that enter no polygon and whose prolonged line enters neither parent polygon
//          (bitangents).
// "Enters" is defined in convex_set.hpp (interior only). A shortest path among convex polygons
// bends only at polygon vertices and leaves each bend along a line tangent to the polygon there,
// so this graph keeps the shortest paths of the full visibility graph with far fewer edges.
// Building is plain double arithmetic (~1 ms for the Eurobot table); the bundle stores it.

#include <array>
#include <span>
#include <string>
#include <vector>

#include "nav/geometry/polygon.hpp"
#include "nav/map/planning_data.hpp"
#include "nav/planning/convex_set.hpp"

namespace nav::planning {

struct GraphNode {
  geometry::Vec2 position;
  int polygon = 0;            ///< index into TangentGraph::polygons
  int vertex = 0;             ///< index of the vertex in that polygon
  geometry::Vec2 prev, next;  ///< the neighbouring vertices (for the tangency test)
};

struct GraphArc {
  int to = 0;
  double length_mm = 0.0;
};

struct TangentGraph {
  ConvexSet polygons;
  std::vector<GraphNode> nodes;
  std::vector<std::array<int, 2>> edges;  ///< undirected, a < b
  /// Arcs of node k: arcs[first_arc[k] .. first_arc[k + 1]).
  std::vector<int> first_arc;
  std::vector<GraphArc> arcs;
  /// Node of each vertex of `polygons` (indexed like ConvexSet::first_vertex(p) + v), -1 for a
  /// vertex inside another polygon.
  std::vector<int> vertex_node;

  int node_count() const { return static_cast<int>(nodes.size()); }
  std::span<const GraphArc> arcs_of(int node) const {
    return {arcs.data() + first_arc[static_cast<std::size_t>(node)],
            arcs.data() + first_arc[static_cast<std::size_t>(node) + 1]};
  }
};

/// True when the line through vertex v (with neighbours prev and next of its convex polygon) in
/// direction d enters the polygon: prev and next lie strictly on opposite sides of it. Generous
/// by kEnterTolerance_mm: near-collinear lines count as tangent.
inline bool line_enters_at_vertex(geometry::Vec2 v, geometry::Vec2 prev, geometry::Vec2 next,
                                  geometry::Vec2 d) {
  const double s1 = cross(d, prev - v), s2 = cross(d, next - v);
  const double tol = kEnterTolerance_mm * (std::abs(d.x) + std::abs(d.y));
  return (s1 > tol && s2 < -tol) || (s1 < -tol && s2 > tol);
}

/// Builds the graph over convex counter-clockwise polygons (the circumscribed expanded pieces).
TangentGraph build_tangent_graph(std::span<const geometry::Polygon> polygons);

/// The graph as stored in the bundle, and back. from_data throws nav::Error when the data does
/// not fit the polygons (indices out of range).
map::GraphData to_data(const TangentGraph& graph, const std::string& shape);
TangentGraph from_data(std::span<const geometry::Polygon> polygons, const map::GraphData& data);

}  // namespace nav::planning
