#pragma once
// Axis-aligned bounding boxes (step 1 of the collision check).

#include <algorithm>
#include <limits>
#include <span>

#include "nav/geometry/vec2.hpp"

namespace nav::geometry {

struct Box {
  Vec2 min{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  Vec2 max{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};

  bool empty() const { return min.x > max.x || min.y > max.y; }
  void add(Vec2 p) {
    min = {std::min(min.x, p.x), std::min(min.y, p.y)};
    max = {std::max(max.x, p.x), std::max(max.y, p.y)};
  }
  void add(const Box& b) {
    if (b.empty()) return;
    add(b.min);
    add(b.max);
  }
  Box inflated(double d) const { return {{min.x - d, min.y - d}, {max.x + d, max.y + d}}; }
  bool contains(Vec2 p) const {
    return p.x >= min.x && p.x <= max.x && p.y >= min.y && p.y <= max.y;
  }
  bool intersects(const Box& b) const {
    return !(b.min.x > max.x || b.max.x < min.x || b.min.y > max.y || b.max.y < min.y);
  }
  double width() const { return max.x - min.x; }
  double height() const { return max.y - min.y; }
};

inline Box bounding_box(std::span<const Vec2> points) {
  Box b;
  for (Vec2 p : points) b.add(p);
  return b;
}

}  // namespace nav::geometry
