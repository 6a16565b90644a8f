// Layers drawn from the map and its precomputed geometry (the bundle as nav-map build wrote it).

#include <cmath>
#include <cstdio>
#include <string>

#include "layers.hpp"
#include "nav/geometry/polygon.hpp"

namespace nav::render {

using geometry::Vec2;

namespace {

Vec2 centroid(std::span<const Vec2> polygon) {
  // Area-weighted, so a convex piece's centroid is inside it however its vertices cluster.
  double a2 = 0.0;
  Vec2 c;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Vec2 p = polygon[i], q = polygon[(i + 1) % polygon.size()];
    const double w = geometry::cross(p, q);
    a2 += w;
    c += (p + q) * w;
  }
  return a2 != 0.0 ? c / (3.0 * a2) : polygon[0];
}

}  // namespace

int draw_obstacles(Canvas& canvas, const Scene& scene, const Style& style) {
  int n = 0;
  for (const map::ObstacleGeometry& o : scene.bundle.obstacles) {
    if (o.border) continue;  // outside the table; the frame stands for the borders
    canvas.polygon(o.polygon, style);
    ++n;
  }
  return n;
}

int draw_pieces(Canvas& canvas, const Scene& scene, const Style& style) {
  int n = 0;
  for (const map::ObstacleGeometry& o : scene.bundle.obstacles) {
    if (o.border) continue;
    for (const geometry::Polygon& piece : o.pieces) {
      canvas.polygon(piece, style);
      ++n;
    }
  }
  return n;
}

int draw_boxes(Canvas& canvas, const Scene& scene, const Style& style) {
  for (const map::ExpandedPieceRef& p : scene.expanded.pieces) canvas.box(p.expanded.box, style);
  return static_cast<int>(scene.expanded.pieces.size());
}

int draw_circumscribed(Canvas& canvas, const Scene& scene, const Style& style) {
  for (const map::ExpandedPieceRef& p : scene.expanded.pieces) {
    canvas.polygon(p.expanded.circumscribed, style);
  }
  return static_cast<int>(scene.expanded.pieces.size());
}

int draw_expanded(Canvas& canvas, const Scene& scene, const Style& style) {
  // One path per element (a segment or a true circular arc), as the collision check sees them.
  int n = 0;
  for (const map::ExpandedPieceRef& p : scene.expanded.pieces) {
    for (const geometry::ExpandedElement& e : p.expanded.elements) {
      canvas.begin_path();
      canvas.add_element(e);
      canvas.paint_path(style);
      ++n;
    }
  }
  return n;
}

std::string expanded_legend(const Scene& scene) {
  return "expanded, r = " + fixed(scene.expanded.radius_mm, 1) + " mm";
}

int draw_robots(Canvas& canvas, const Scene& scene, const Style& style) {
  std::vector<RobotAt> at = scene.options.robots;
  if (at.empty()) {
    for (const map::Goal& g : scene.bundle.map.goals) at.push_back({g.pose, ""});
  }
  Style fulcrum = style;
  fulcrum.fill = style.stroke;
  fulcrum.line_width_px = 0.0;
  for (const RobotAt& r : at) {
    const map::RobotShape* shape =
        r.shape.empty() ? &scene.robot_shape : scene.bundle.map.robot.find_shape(r.shape);
    if (shape == nullptr) shape = &scene.robot_shape;  // checked before drawing starts
    geometry::Polygon world;
    for (Vec2 v : shape->polygon) world.push_back(geometry::to_world(r.pose, v));
    canvas.polygon(world, style);
    canvas.dot(r.pose.position(), 2.2, fulcrum);
  }
  return static_cast<int>(at.size());
}

std::string robot_legend(const Scene& scene) {
  return "robot '" + scene.robot_shape.name + "'" +
         (scene.options.robots.empty() ? " at goals" : "");
}

int draw_goals(Canvas& canvas, const Scene& scene, const Style& style) {
  Style marker = style;
  marker.fill = {1, 1, 1, 1};
  for (const map::Goal& g : scene.bundle.map.goals) {
    const double th = g.pose.theta_rad;
    canvas.arrow(g.pose.position(), th, 26.0, style);
    canvas.dot(g.pose.position(), 3.2, marker);
    // The name on the side away from the arrow.
    const bool arrow_right = std::cos(th) >= -1e-9;
    canvas.text(g.pose.position(), {arrow_right ? -7.0 : 7.0, 4.0}, g.name, 10.0, style.stroke,
                arrow_right ? Anchor::right : Anchor::left, true);
  }
  return static_cast<int>(scene.bundle.map.goals.size());
}

int draw_names(Canvas& canvas, const Scene& scene, const Style& style) {
  int n = 0;
  const double size_px = 9.0;
  for (const map::ObstacleGeometry& o : scene.bundle.obstacles) {
    if (o.border || o.pieces.empty()) continue;
    // Inside the largest piece when the name fits there, else above the obstacle.
    const geometry::Polygon* largest = &o.pieces[0];
    for (const geometry::Polygon& p : o.pieces) {
      if (geometry::area(p) > geometry::area(*largest)) largest = &p;
    }
    const geometry::Box b = geometry::bounding_box(o.polygon);
    const geometry::Box lb = geometry::bounding_box(*largest);
    const double w_px = canvas.text_width_px(o.name, size_px);
    const double room_px = lb.width() * canvas.scale_px_per_mm();
    const double tall_px = lb.height() * canvas.scale_px_per_mm();
    if (w_px + 4.0 * canvas.ui() <= room_px && tall_px >= 14.0 * canvas.ui()) {
      canvas.text(centroid(*largest), {0.0, 3.5}, o.name, size_px, {1, 1, 1, 0.95}, Anchor::center);
    } else {
      canvas.text({(b.min.x + b.max.x) / 2, b.max.y}, {0.0, -4.0}, o.name, size_px, style.stroke,
                  Anchor::center);
    }
    ++n;
  }
  return n;
}

}  // namespace nav::render
