#include "nav/planning/tangent_graph.hpp"

#include <algorithm>

#include "nav/core/error.hpp"

namespace nav::planning {

using geometry::Polygon;
using geometry::Vec2;

namespace {

TangentGraph make_nodes(std::span<const Polygon> polygons) {
  TangentGraph g;
  g.polygons = ConvexSet(polygons);
  g.vertex_node.assign(static_cast<std::size_t>(g.polygons.vertex_count()), -1);
  return g;
}

void add_node(TangentGraph& g, int p, int v) {
  const auto verts = g.polygons.vertices(p);
  const auto n = static_cast<int>(verts.size());
  GraphNode node;
  node.position = verts[static_cast<std::size_t>(v)];
  node.polygon = p;
  node.vertex = v;
  node.prev = verts[static_cast<std::size_t>((v + n - 1) % n)];
  node.next = verts[static_cast<std::size_t>((v + 1) % n)];
  g.vertex_node[static_cast<std::size_t>(g.polygons.first_vertex(p) + v)] = g.node_count();
  g.nodes.push_back(node);
}

void make_arcs(TangentGraph& g) {
  std::vector<int> degree(g.nodes.size() + 1, 0);
  for (const auto& e : g.edges) {
    ++degree[static_cast<std::size_t>(e[0])];
    ++degree[static_cast<std::size_t>(e[1])];
  }
  g.first_arc.assign(g.nodes.size() + 1, 0);
  for (std::size_t k = 0; k < g.nodes.size(); ++k) g.first_arc[k + 1] = g.first_arc[k] + degree[k];
  g.arcs.assign(static_cast<std::size_t>(g.first_arc.back()), {});
  std::vector<int> fill(g.first_arc.begin(), g.first_arc.end() - 1);
  for (const auto& e : g.edges) {
    const double len = distance(g.nodes[static_cast<std::size_t>(e[0])].position,
                                g.nodes[static_cast<std::size_t>(e[1])].position);
    g.arcs[static_cast<std::size_t>(fill[static_cast<std::size_t>(e[0])]++)] = {e[1], len};
    g.arcs[static_cast<std::size_t>(fill[static_cast<std::size_t>(e[1])]++)] = {e[0], len};
  }
}

}  // namespace

TangentGraph build_tangent_graph(std::span<const Polygon> polygons) {
  TangentGraph g = make_nodes(polygons);
  const int np = g.polygons.size();
  std::vector<int> first_node(static_cast<std::size_t>(np) + 1, 0);
  for (int p = 0; p < np; ++p) {
    const auto verts = g.polygons.vertices(p);
    for (int v = 0; v < static_cast<int>(verts.size()); ++v) {
      if (!g.polygons.point_inside_any(verts[static_cast<std::size_t>(v)], p)) add_node(g, p, v);
    }
    first_node[static_cast<std::size_t>(p) + 1] = g.node_count();
  }

  // (a) sides between two nodes.
  for (int p = 0; p < np; ++p) {
    const auto verts = g.polygons.vertices(p);
    const auto n = static_cast<int>(verts.size());
    const int base = g.polygons.first_vertex(p);
    for (int v = 0; v < n; ++v) {
      const int a = g.vertex_node[static_cast<std::size_t>(base + v)];
      const int b = g.vertex_node[static_cast<std::size_t>(base + (v + 1) % n)];
      if (a < 0 || b < 0) continue;
      if (g.polygons.segment_enters_any(verts[static_cast<std::size_t>(v)],
                                        verts[static_cast<std::size_t>((v + 1) % n)])) {
        continue;
      }
      g.edges.push_back({std::min(a, b), std::max(a, b)});
    }
  }

  // (b) bitangents: tangent at both ends (cheap), then the visibility test (costly).
  for (int p = 0; p < np; ++p) {
    for (int q = p + 1; q < np; ++q) {
      for (int a = first_node[static_cast<std::size_t>(p)];
           a < first_node[static_cast<std::size_t>(p) + 1]; ++a) {
        const GraphNode& na = g.nodes[static_cast<std::size_t>(a)];
        for (int b = first_node[static_cast<std::size_t>(q)];
             b < first_node[static_cast<std::size_t>(q) + 1]; ++b) {
          const GraphNode& nb = g.nodes[static_cast<std::size_t>(b)];
          const Vec2 d = nb.position - na.position;
          if (line_enters_at_vertex(na.position, na.prev, na.next, d)) continue;
          if (line_enters_at_vertex(nb.position, nb.prev, nb.next, d)) continue;
          if (g.polygons.segment_enters_any(na.position, nb.position)) continue;
          g.edges.push_back({a, b});
        }
      }
    }
  }
  make_arcs(g);
  return g;
}

map::GraphData to_data(const TangentGraph& g, const std::string& shape) {
  map::GraphData d;
  d.shape = shape;
  for (const GraphNode& n : g.nodes) d.nodes.push_back({n.polygon, n.vertex});
  d.edges = g.edges;
  return d;
}

TangentGraph from_data(std::span<const Polygon> polygons, const map::GraphData& data) {
  TangentGraph g = make_nodes(polygons);
  for (const auto& [p, v] : data.nodes) {
    if (p < 0 || p >= g.polygons.size() || v < 0 ||
        v >= static_cast<int>(g.polygons.vertices(p).size()) ||
        g.vertex_node[static_cast<std::size_t>(g.polygons.first_vertex(p) + v)] >= 0) {
      throw Error("tangent graph of shape '" + data.shape + "': node [" + std::to_string(p) + ", " +
                  std::to_string(v) + "] is not a vertex of the expanded pieces (or repeated)");
    }
    add_node(g, p, v);
  }
  for (const auto& [a, b] : data.edges) {
    if (a < 0 || b < 0 || a >= g.node_count() || b >= g.node_count() || a == b) {
      throw Error("tangent graph of shape '" + data.shape + "': edge [" + std::to_string(a) + ", " +
                  std::to_string(b) + "] refers to a missing node");
    }
  }
  g.edges = data.edges;
  make_arcs(g);
  return g;
}

}  // namespace nav::planning
