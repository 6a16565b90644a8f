#include "nav/planning/convex_set.hpp"

#include <algorithm>
#include <cmath>

namespace nav::planning {

using geometry::Box;
using geometry::Vec2;

namespace {

bool boxes_overlap(const Box& polygon_box, Vec2 a, Vec2 b) {
  return !(std::max(a.x, b.x) < polygon_box.min.x || std::min(a.x, b.x) > polygon_box.max.x ||
           std::max(a.y, b.y) < polygon_box.min.y || std::min(a.y, b.y) > polygon_box.max.y);
}

}  // namespace

bool inside_interval(const ConvexView& p, Vec2 a, Vec2 b, double& t0, double& t1, double depth_mm) {
  // Cyrus-Beck clipping against the half-planes depth > tolerance; an edge with both ends
  // outside separates the segment from the interior, which ends most tests early.
  double lo = 0.0, hi = 1.0;
  const std::size_t n = p.vertices.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double da = p.offsets[i] - dot(p.normals[i], a) - depth_mm;
    const double db = p.offsets[i] - dot(p.normals[i], b) - depth_mm;
    if (da <= 0.0 && db <= 0.0) return false;
    if (da > 0.0 && db > 0.0) continue;
    const double t = da / (da - db);
    if (da <= 0.0) {
      lo = std::max(lo, t);
    } else {
      hi = std::min(hi, t);
    }
    if (lo >= hi) return false;
  }
  t0 = lo;
  t1 = hi;
  return lo < hi;
}

bool segment_enters(const ConvexView& p, Vec2 a, Vec2 b) {
  if (!boxes_overlap(p.box, a, b)) return false;
  double t0 = 0.0, t1 = 0.0;
  return inside_interval(p, a, b, t0, t1);
}

bool point_inside(const ConvexView& p, Vec2 q) {
  if (!p.box.contains(q)) return false;
  for (std::size_t i = 0; i < p.vertices.size(); ++i) {
    if (p.offsets[i] - dot(p.normals[i], q) <= kEnterTolerance_mm) return false;
  }
  return true;
}

ConvexSet::ConvexSet(std::span<const geometry::Polygon> polygons) {
  std::size_t total = 0;
  for (const auto& p : polygons) total += p.size();
  reserve(static_cast<int>(polygons.size()), static_cast<int>(total));
  for (const auto& p : polygons) add(p);
}

void ConvexSet::reserve(int polygons, int vertices) {
  const std::size_t v = vertices_.size() + static_cast<std::size_t>(vertices);
  vertices_.reserve(v);
  normals_.reserve(v);
  offsets_.reserve(v);
  starts_.reserve(starts_.size() + static_cast<std::size_t>(polygons));
  boxes_.reserve(boxes_.size() + static_cast<std::size_t>(polygons));
}

int ConvexSet::add(std::span<const Vec2> poly) {
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = poly[i], b = poly[(i + 1) % n];
    const Vec2 e = b - a;
    const double len = norm(e);
    const Vec2 normal = len > 0.0 ? Vec2{e.y / len, -e.x / len} : Vec2{};
    vertices_.push_back(a);
    normals_.push_back(normal);
    offsets_.push_back(dot(normal, a));
  }
  starts_.push_back(static_cast<int>(vertices_.size()));
  boxes_.push_back(geometry::bounding_box(poly));
  return size() - 1;
}

void ConvexSet::truncate(int count) {
  if (count >= size()) return;
  const auto end = static_cast<std::size_t>(starts_[static_cast<std::size_t>(count)]);
  vertices_.resize(end);
  normals_.resize(end);
  offsets_.resize(end);
  starts_.resize(static_cast<std::size_t>(count) + 1);
  boxes_.resize(static_cast<std::size_t>(count));
}

std::span<const Vec2> ConvexSet::vertices(int i) const {
  const auto s = static_cast<std::size_t>(starts_[static_cast<std::size_t>(i)]);
  const auto e = static_cast<std::size_t>(starts_[static_cast<std::size_t>(i) + 1]);
  return {vertices_.data() + s, e - s};
}

ConvexView ConvexSet::view(int i) const {
  const auto s = static_cast<std::size_t>(starts_[static_cast<std::size_t>(i)]);
  const auto e = static_cast<std::size_t>(starts_[static_cast<std::size_t>(i) + 1]);
  return {{vertices_.data() + s, e - s},
          {normals_.data() + s, e - s},
          {offsets_.data() + s, e - s},
          boxes_[static_cast<std::size_t>(i)]};
}

bool ConvexSet::segment_enters_any(Vec2 a, Vec2 b, int skip_a, int skip_b) const {
  for (int i = 0; i < size(); ++i) {
    if (i == skip_a || i == skip_b) continue;
    if (!boxes_overlap(boxes_[static_cast<std::size_t>(i)], a, b)) continue;
    double t0 = 0.0, t1 = 0.0;
    if (inside_interval(view(i), a, b, t0, t1)) return true;
  }
  return false;
}

bool ConvexSet::segment_enters_range(Vec2 a, Vec2 b, int first, int last) const {
  for (int i = first; i < last; ++i) {
    if (!boxes_overlap(boxes_[static_cast<std::size_t>(i)], a, b)) continue;
    double t0 = 0.0, t1 = 0.0;
    if (inside_interval(view(i), a, b, t0, t1)) return true;
  }
  return false;
}

bool ConvexSet::point_inside_any(Vec2 p, int skip) const {
  for (int i = 0; i < size(); ++i) {
    if (i != skip && point_inside(view(i), p)) return true;
  }
  return false;
}

}  // namespace nav::planning
