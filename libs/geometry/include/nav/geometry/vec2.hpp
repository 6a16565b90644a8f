#pragma once
// Plain 2-D value types in millimetres. Double arithmetic only: this header is used by the
// runtime; exact predicates live in nav/geometry/exact.hpp (CGAL, offline).

#include <cmath>

namespace nav::geometry {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;

  constexpr Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
  constexpr Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
  constexpr Vec2 operator-() const { return {-x, -y}; }
  constexpr Vec2 operator*(double s) const { return {x * s, y * s}; }
  constexpr Vec2 operator/(double s) const { return {x / s, y / s}; }
  constexpr Vec2& operator+=(Vec2 o) {
    x += o.x;
    y += o.y;
    return *this;
  }
  constexpr Vec2& operator-=(Vec2 o) {
    x -= o.x;
    y -= o.y;
    return *this;
  }
  constexpr bool operator==(const Vec2&) const = default;
};

constexpr Vec2 operator*(double s, Vec2 v) { return {s * v.x, s * v.y}; }
constexpr double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
/// z of the 3-D cross product: > 0 when b is counter-clockwise from a.
constexpr double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double norm(Vec2 a) { return std::hypot(a.x, a.y); }
constexpr double norm2(Vec2 a) { return dot(a, a); }
inline double distance(Vec2 a, Vec2 b) { return norm(a - b); }
/// Rotated by +90° (counter-clockwise).
constexpr Vec2 perp(Vec2 a) { return {-a.y, a.x}; }
inline Vec2 rotated(Vec2 a, double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  return {c * a.x - s * a.y, s * a.x + c * a.y};
}
/// Twice the signed area of triangle abc, > 0 for a left turn (floating point, not exact).
constexpr double orient(Vec2 a, Vec2 b, Vec2 c) { return cross(b - a, c - a); }

/// A pose of the robot's fulcrum in the world frame.
struct Pose {
  double x_mm = 0.0;
  double y_mm = 0.0;
  double theta_rad = 0.0;
  constexpr Vec2 position() const { return {x_mm, y_mm}; }
};

/// Robot-frame point to world frame.
inline Vec2 to_world(const Pose& pose, Vec2 p) {
  return pose.position() + rotated(p, pose.theta_rad);
}

}  // namespace nav::geometry
