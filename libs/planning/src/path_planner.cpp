#include "nav/planning/path_planner.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <queue>

namespace nav::planning {

using geometry::Vec2;

const char* to_string(PathStatus s) {
  switch (s) {
    case PathStatus::found:
      return "found";
    case PathStatus::no_path:
      return "no_path";
    case PathStatus::invalid_point:
      return "invalid_point";
  }
  return "unknown";
}

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

bool finite(Vec2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }

double box_distance2(const geometry::Box& b, Vec2 p) {
  const double dx = std::max({b.min.x - p.x, 0.0, p.x - b.max.x});
  const double dy = std::max({b.min.y - p.y, 0.0, p.y - b.max.y});
  return dx * dx + dy * dy;
}

// Half-angle of the largest arc step whose circumscribed segment stands out at most
// overshoot_mm from a circle of radius r.
double max_half_step_rad(double r, double overshoot_mm) {
  return std::acos(std::min(1.0, r / (r + overshoot_mm)));
}
}  // namespace

PathPlanner::PathPlanner(const TangentGraph& graph, double robot_radius_mm,
                         const PlannerOptions& options)
    : graph_(&graph), robot_radius_mm_(robot_radius_mm), options_(options), all_(graph.polygons) {
  static_count_ = all_.size();
  static_nodes_ = graph.node_count();
  const int moving_vertices = options_.max_moving_obstacles * options_.max_moving_vertices;
  all_.reserve(options_.max_moving_obstacles, moving_vertices);
  const auto nodes = static_cast<std::size_t>(static_nodes_ + moving_vertices + 2);
  pos_.resize(nodes);
  prev_.resize(nodes);
  next_.resize(nodes);
  polygon_.assign(nodes, -1);
  valid_.assign(nodes, 1);
  base_valid_.assign(nodes, 1);
  closed_.assign(nodes, 0);
  g_.assign(nodes, kInf);
  parent_.assign(nodes, -1);
  for (int k = 0; k < static_nodes_; ++k) {
    const GraphNode& n = graph.nodes[static_cast<std::size_t>(k)];
    pos_[static_cast<std::size_t>(k)] = n.position;
    prev_[static_cast<std::size_t>(k)] = n.prev;
    next_[static_cast<std::size_t>(k)] = n.next;
    polygon_[static_cast<std::size_t>(k)] = n.polygon;
  }
  vertex_node_ = graph.vertex_node;
  vertex_node_.reserve(vertex_node_.size() + static_cast<std::size_t>(moving_vertices));
  heap_.reserve(graph.arcs.size() + nodes * 4);
  scratch_polygon_.reserve(static_cast<std::size_t>(options_.max_moving_vertices));
  waypoints_.reserve(nodes + 4);
}

void PathPlanner::clear_moving_obstacles() {
  all_.truncate(static_count_);
  vertex_node_.resize(graph_->vertex_node.size());
  moving_nodes_ = 0;
  has_moving_ = false;
  std::copy(base_valid_.begin(), base_valid_.begin() + static_nodes_, valid_.begin());
}

bool PathPlanner::add_moving_polygon(std::span<const Vec2> v) {
  const int p = all_.add(v);
  const auto n = static_cast<int>(v.size());
  for (int i = 0; i < n; ++i) {
    const auto id = static_cast<std::size_t>(static_nodes_ + moving_nodes_);
    pos_[id] = v[static_cast<std::size_t>(i)];
    prev_[id] = v[static_cast<std::size_t>((i + n - 1) % n)];
    next_[id] = v[static_cast<std::size_t>((i + 1) % n)];
    polygon_[id] = p;
    vertex_node_.push_back(static_cast<int>(id));
    ++moving_nodes_;
  }
  return true;
}

bool PathPlanner::set_moving_obstacles(std::span<const MovingObstacle> obstacles) {
  clear_moving_obstacles();
  if (static_cast<int>(obstacles.size()) > options_.max_moving_obstacles) return false;
  const auto cap = static_cast<std::size_t>(options_.max_moving_vertices);
  for (const MovingObstacle& o : obstacles) {
    scratch_polygon_.clear();
    if (o.polygon.empty()) {
      const double r = o.radius_mm + robot_radius_mm_;
      const double half = max_half_step_rad(r, options_.moving_overshoot_mm);
      auto k = static_cast<std::size_t>(std::ceil(std::numbers::pi / std::max(half, 1e-9)));
      k = std::clamp<std::size_t>(k, 8, cap);
      scratch_polygon_.resize(k);  // within the reserved capacity: no allocation
      geometry::disc_polygon(o.center, r, scratch_polygon_);
    } else {
      // Minkowski sum with the robot's disc: at each vertex, the arc between the outward normals
      // of its two edges is replaced by tangent segments.
      const std::size_t n = o.polygon.size();
      if (n < 3 || 2 * n > cap) {
        clear_moving_obstacles();
        return false;
      }
      const double r = robot_radius_mm_;
      double step = 2 * max_half_step_rad(r, options_.moving_overshoot_mm);
      step = std::max(step, 2 * std::numbers::pi / static_cast<double>(cap - n));
      step = std::min(step, std::numbers::pi / 2);
      for (std::size_t i = 0; i < n; ++i) {
        const Vec2 v = o.polygon[i];
        const Vec2 e_in = v - o.polygon[(i + n - 1) % n];
        const Vec2 e_out = o.polygon[(i + 1) % n] - v;
        const double a0 = std::atan2(-e_in.x, e_in.y);  // outward normal of the incoming edge
        double sweep = std::atan2(cross(e_in, e_out), dot(e_in, e_out));
        if (sweep <= 1e-12) continue;  // straight (or reflex: not convex) vertex, no arc
        const auto k = static_cast<std::size_t>(std::ceil(sweep / step));
        const double s = sweep / static_cast<double>(k);
        const double reach = r / std::cos(s / 2);
        for (std::size_t j = 0; j < k && scratch_polygon_.size() < cap; ++j) {
          const double a = a0 + s * (static_cast<double>(j) + 0.5);
          scratch_polygon_.push_back(v + Vec2{std::cos(a), std::sin(a)} * reach);
        }
      }
      if (scratch_polygon_.size() < 3) {
        clear_moving_obstacles();
        return false;
      }
    }
    add_moving_polygon(scratch_polygon_);
  }
  has_moving_ = !obstacles.empty();
  // Static nodes inside a moving polygon drop out; moving vertices inside any other polygon too.
  for (int k = 0; k < static_nodes_; ++k) {
    if (!valid_[static_cast<std::size_t>(k)]) continue;
    for (int p = static_count_; p < all_.size(); ++p) {
      if (point_inside(all_.view(p), pos_[static_cast<std::size_t>(k)])) {
        valid_[static_cast<std::size_t>(k)] = 0;
        break;
      }
    }
  }
  for (int k = static_nodes_; k < static_nodes_ + moving_nodes_; ++k) {
    valid_[static_cast<std::size_t>(k)] =
        all_.point_inside_any(pos_[static_cast<std::size_t>(k)],
                              polygon_[static_cast<std::size_t>(k)])
            ? 0
            : 1;
  }
  return true;
}

bool PathPlanner::nearest_free_point(Vec2 p, Vec2& out) const {
  if (!all_.point_inside_any(p)) {
    out = p;
    return true;
  }
  double best2 = kInf;
  constexpr int kMaxIntervals = 64;
  std::array<std::pair<double, double>, kMaxIntervals> blocked{};
  for (int q = 0; q < all_.size(); ++q) {
    if (box_distance2(all_.box(q), p) >= best2) continue;
    const auto v = all_.vertices(q);
    const std::size_t n = v.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 a = v[i], b = v[(i + 1) % n], e = b - a;
      const double len2 = norm2(e);
      if (len2 <= 0) continue;
      const double t_star = std::clamp(dot(p - a, e) / len2, 0.0, 1.0);
      if (norm2(a + e * t_star - p) >= best2) continue;
      // The parts of this side inside other polygons, grown by the tolerance so that their ends
      // are certainly outside.
      int count = 0;
      for (int r = 0; r < all_.size() && count < kMaxIntervals; ++r) {
        if (r == q) continue;
        double t0 = 0, t1 = 0;
        if (inside_interval(all_.view(r), a, b, t0, t1, -kEnterTolerance_mm)) {
          blocked[static_cast<std::size_t>(count++)] = {t0, t1};
        }
      }
      double lo = t_star, hi = t_star;
      bool grew = true, covered = false;
      while (grew) {
        grew = false;
        for (int k = 0; k < count; ++k) {
          const auto [t0, t1] = blocked[static_cast<std::size_t>(k)];
          if (t0 <= hi && t1 >= lo && (t0 < lo || t1 > hi || !covered)) {
            if (t0 < lo || t1 > hi) grew = true;
            lo = std::min(lo, t0);
            hi = std::max(hi, t1);
            covered = true;
          }
        }
      }
      const auto consider = [&](double t) {
        const Vec2 c = a + e * t;
        const double d2 = norm2(c - p);
        if (d2 < best2) {
          best2 = d2;
          out = c;
        }
      };
      if (!covered) {
        consider(t_star);
      } else {
        if (lo > 0.0) consider(lo);
        if (hi < 1.0) consider(hi);
      }
    }
  }
  return best2 < kInf;
}

void PathPlanner::relax(int from, int to, double length_mm) {
  const double g = g_[static_cast<std::size_t>(from)] + length_mm;
  if (g >= g_[static_cast<std::size_t>(to)]) return;
  g_[static_cast<std::size_t>(to)] = g;
  parent_[static_cast<std::size_t>(to)] = from;
  const double f =
      g + distance(pos_[static_cast<std::size_t>(to)], pos_[static_cast<std::size_t>(goal_)]);
  heap_.emplace_back(f, to);
  std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
}

void PathPlanner::relax_if_visible(int from, int to) {
  const Vec2 a = pos_[static_cast<std::size_t>(from)], b = pos_[static_cast<std::size_t>(to)];
  const double len = distance(a, b);
  const double g = g_[static_cast<std::size_t>(from)] + len;
  if (g >= g_[static_cast<std::size_t>(to)] || g >= g_[static_cast<std::size_t>(goal_)]) return;
  if (all_.segment_enters_any(a, b)) return;
  relax(from, to, len);
}

void PathPlanner::expand_node(int u) {
  const auto uu = static_cast<std::size_t>(u);
  const Vec2 pu = pos_[uu];
  const bool u_is_vertex = u != start_;
  const auto tangent_at_u = [&](Vec2 d) {
    return !u_is_vertex || !line_enters_at_vertex(pu, prev_[uu], next_[uu], d);
  };
  // Static arcs, skipped when a moving obstacle blocks them.
  if (u < static_nodes_) {
    for (const GraphArc& arc : graph_->arcs_of(u)) {
      const auto w = static_cast<std::size_t>(arc.to);
      if (closed_[w] || !valid_[w]) continue;
      if (g_[uu] + arc.length_mm >= g_[w]) continue;
      if (has_moving_ && all_.segment_enters_range(pu, pos_[w], static_count_, all_.size())) {
        continue;
      }
      relax(u, arc.to, arc.length_mm);
    }
  }
  // Vertices reached by a line tangent at both ends that are not (or not yet) arcs: every
  // vertex from the start, moving vertices from a static node, everything from a moving node.
  const bool from_start = u == start_;
  const bool from_moving = u >= static_nodes_ && u < static_nodes_ + moving_nodes_;
  if (from_start || from_moving || has_moving_) {
    const int first_polygon = (from_start || from_moving) ? 0 : static_count_;
    for (int p = first_polygon; p < all_.size(); ++p) {
      if (p == polygon_[uu]) {
        if (!from_moving) continue;
        // A moving polygon's own sides.
        const int base = all_.first_vertex(p);
        const int n = static_cast<int>(all_.vertices(p).size());
        const int i = u - vertex_node_[static_cast<std::size_t>(base)];
        for (int w : {vertex_node_[static_cast<std::size_t>(base + (i + 1) % n)],
                      vertex_node_[static_cast<std::size_t>(base + (i + n - 1) % n)]}) {
          if (valid_[static_cast<std::size_t>(w)] && !closed_[static_cast<std::size_t>(w)]) {
            relax_if_visible(u, w);
          }
        }
        continue;
      }
      const auto verts = all_.vertices(p);
      const int base = all_.first_vertex(p);
      for (std::size_t i = 0; i < verts.size(); ++i) {
        const int w = vertex_node_[static_cast<std::size_t>(base) + i];
        if (w < 0) continue;
        const auto ww = static_cast<std::size_t>(w);
        if (!valid_[ww] || closed_[ww]) continue;
        const Vec2 d = verts[i] - pu;
        if (line_enters_at_vertex(verts[i], prev_[ww], next_[ww], d) || !tangent_at_u(d)) continue;
        relax_if_visible(u, w);
      }
    }
  }
  if (tangent_at_u(pos_[static_cast<std::size_t>(goal_)] - pu)) relax_if_visible(u, goal_);
}

PathResult PathPlanner::plan(Vec2 start, Vec2 goal) {
  PathResult result;
  waypoints_.clear();
  if (!finite(start) || !finite(goal)) {
    result.status = PathStatus::invalid_point;
    return result;
  }
  Vec2 from = start, to = goal;
  if (!nearest_free_point(start, from) || !nearest_free_point(goal, to)) {
    result.status = PathStatus::no_path;
    return result;
  }
  result.start_moved = !(from == start);
  result.goal_moved = !(to == goal);

  start_ = static_nodes_ + moving_nodes_;
  goal_ = start_ + 1;
  const auto count = static_cast<std::size_t>(goal_ + 1);
  std::fill(g_.begin(), g_.begin() + static_cast<std::ptrdiff_t>(count), kInf);
  std::fill(closed_.begin(), closed_.begin() + static_cast<std::ptrdiff_t>(count), 0);
  pos_[static_cast<std::size_t>(start_)] = from;
  pos_[static_cast<std::size_t>(goal_)] = to;
  polygon_[static_cast<std::size_t>(start_)] = -1;
  polygon_[static_cast<std::size_t>(goal_)] = -1;
  valid_[static_cast<std::size_t>(start_)] = valid_[static_cast<std::size_t>(goal_)] = 1;
  parent_[static_cast<std::size_t>(start_)] = -1;
  g_[static_cast<std::size_t>(start_)] = 0.0;
  heap_.clear();
  heap_.emplace_back(distance(from, to), start_);
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
    const int u = heap_.back().second;
    heap_.pop_back();
    const auto uu = static_cast<std::size_t>(u);
    if (closed_[uu]) continue;
    closed_[uu] = 1;
    if (u == goal_) break;
    expand_node(u);
  }
  if (!closed_[static_cast<std::size_t>(goal_)]) {
    result.status = PathStatus::no_path;
    return result;
  }
  if (result.goal_moved) waypoints_.push_back(goal);
  for (int k = goal_; k >= 0; k = parent_[static_cast<std::size_t>(k)]) {
    waypoints_.push_back(pos_[static_cast<std::size_t>(k)]);
  }
  if (result.start_moved) waypoints_.push_back(start);
  std::reverse(waypoints_.begin(), waypoints_.end());
  result.status = PathStatus::found;
  result.length_mm =
      g_[static_cast<std::size_t>(goal_)] + distance(start, from) + distance(to, goal);
  result.waypoints = waypoints_;
  return result;
}

std::vector<double> node_distances(const TangentGraph& graph, Vec2 point) {
  const int n = graph.node_count();
  std::vector<double> d(static_cast<std::size_t>(n), kInf);
  PathPlanner planner(graph, 0.0);
  Vec2 from;
  if (!planner.nearest_free_point(point, from)) return d;
  const double offset = distance(point, from);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  for (int k = 0; k < n; ++k) {
    const GraphNode& node = graph.nodes[static_cast<std::size_t>(k)];
    if (line_enters_at_vertex(node.position, node.prev, node.next, node.position - from)) continue;
    if (graph.polygons.segment_enters_any(from, node.position)) continue;
    d[static_cast<std::size_t>(k)] = offset + distance(from, node.position);
    queue.emplace(d[static_cast<std::size_t>(k)], k);
  }
  while (!queue.empty()) {
    const auto [du, u] = queue.top();
    queue.pop();
    if (du > d[static_cast<std::size_t>(u)]) continue;
    for (const GraphArc& arc : graph.arcs_of(u)) {
      if (du + arc.length_mm < d[static_cast<std::size_t>(arc.to)]) {
        d[static_cast<std::size_t>(arc.to)] = du + arc.length_mm;
        queue.emplace(du + arc.length_mm, arc.to);
      }
    }
  }
  return d;
}

}  // namespace nav::planning
