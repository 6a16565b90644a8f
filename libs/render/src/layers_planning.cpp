// Layers drawn from the planning artefacts: the NF grid as a colour map with contour lines, the
// tangent graph, and one path query through it (nav::planning, as nav-run plans).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "layers.hpp"
#include "nav/collision/world.hpp"
#include "nav/dwa/docking.hpp"
#include "nav/geometry/kinematics.hpp"
#include "nav/planning/artefacts.hpp"
#include "nav/planning/path_planner.hpp"

namespace nav::render {

using geometry::Vec2;

namespace {

Rgba mix(Rgba a, Rgba b, double t) {
  return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t, 1.0};
}

Rgba ramp(std::span<const Rgba> stops, double t) {
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
  const double x = t * static_cast<double>(stops.size() - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(x), stops.size() - 2);
  return mix(stops[i], stops[i + 1], x - static_cast<double>(i));
}

}  // namespace

// Light enough that obstacles, expanded shapes and paths stay readable on top.
Rgba nf_colour(double t) {
  static constexpr Rgba stops[] = {rgb(0xfde9a9), rgb(0xb8e0a0), rgb(0x7cc9b8), rgb(0x7aa6d6),
                                   rgb(0x9b8ccf)};
  return ramp(stops, t);
}

Rgba speed_colour(double t) {
  static constexpr Rgba stops[] = {rgb(0x2c7bb6), rgb(0x38b2a3), rgb(0xa6d96a), rgb(0xfdae61),
                                   rgb(0xd7191c)};
  return ramp(stops, t);
}

bool segment_meets_box(Vec2 a, Vec2 b, const geometry::Box& box) {
  // Liang-Barsky clipping of a + t (b - a), t in [0, 1].
  double t0 = 0.0, t1 = 1.0;
  const Vec2 d = b - a;
  const double p[4] = {-d.x, d.x, -d.y, d.y};
  const double q[4] = {a.x - box.min.x, box.max.x - a.x, a.y - box.min.y, box.max.y - a.y};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double r = q[i] / p[i];
    if (p[i] < 0.0) {
      t0 = std::max(t0, r);
    } else {
      t1 = std::min(t1, r);
    }
    if (t0 > t1) return false;
  }
  return true;
}

double nf_contour_step(const map::NavGrid& grid) {
  double top = 0.0;
  for (float v : grid.values) {
    if (std::isfinite(v)) top = std::max(top, static_cast<double>(v));
  }
  if (!(top > 0.0)) return 0.0;
  const double want = top / 12.0;
  double decade = std::pow(10.0, std::floor(std::log10(want)));
  for (;;) {
    for (double m : {1.0, 2.0, 2.5, 5.0}) {
      if (m * decade >= want * (1 - 1e-12)) return m * decade;
    }
    decade *= 10.0;
  }
}

int draw_nf(Canvas& canvas, const Scene& scene, const Style& style) {
  if (scene.options.goal.empty()) {
    scene.out->label = "NF (needs --goal NAME)";
    return 0;
  }
  const map::NavGrid* grid = scene.bundle.find_nav_grid(scene.options.goal, scene.options.shape);
  if (grid == nullptr || grid->width <= 0 || grid->height <= 0) return 0;  // checked in resolve()
  double top = 0.0;
  for (float v : grid->values) {
    if (std::isfinite(v)) top = std::max(top, static_cast<double>(v));
  }
  // ---- the colour map: one image pixel per cell, drawn under the world matrix
  cairo_t* cr = canvas.cairo();
  std::unique_ptr<cairo_surface_t, void (*)(cairo_surface_t*)> image(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, grid->width, grid->height),
      cairo_surface_destroy);
  cairo_surface_flush(image.get());
  unsigned char* data = cairo_image_surface_get_data(image.get());
  const int stride = cairo_image_surface_get_stride(image.get());
  const Rgba unreachable = style.fill;
  for (int iy = 0; iy < grid->height; ++iy) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + (grid->height - 1 - iy) * stride);
    for (int ix = 0; ix < grid->width; ++ix) {
      const float v = grid->at(ix, iy);
      const Rgba c = std::isfinite(v) ? nf_colour(static_cast<double>(v) / top) : unreachable;
      const auto q = [](double x) { return static_cast<std::uint32_t>(std::lround(x * 255.0)); };
      row[ix] = (q(c.r) << 16) | (q(c.g) << 8) | q(c.b);
    }
  }
  cairo_surface_mark_dirty(image.get());
  canvas.begin_path();  // world matrix
  cairo_save(cr);
  cairo_translate(cr, grid->origin_mm.x, grid->origin_mm.y + grid->height * grid->resolution_mm);
  cairo_scale(cr, grid->resolution_mm, -grid->resolution_mm);
  cairo_rectangle(cr, 0, 0, grid->width, grid->height);
  cairo_set_source_surface(cr, image.get(), 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_fill(cr);
  cairo_restore(cr);

  // ---- contour lines (marching squares between cell centres), one path per level
  const double step = nf_contour_step(*grid);
  int levels = 0;
  if (step > 0.0) {
    const int n_levels = static_cast<int>(std::floor(top / step));
    const double res = grid->resolution_mm;
    auto centre = [&](double fx, double fy) {
      return grid->origin_mm + Vec2{(fx + 0.5) * res, (fy + 0.5) * res};
    };
    for (int k = 1; k <= n_levels; ++k) {
      const double level = k * step;
      canvas.begin_path();
      bool any = false;
      for (int iy = 0; iy + 1 < grid->height; ++iy) {
        for (int ix = 0; ix + 1 < grid->width; ++ix) {
          const double v[4] = {grid->at(ix, iy), grid->at(ix + 1, iy), grid->at(ix + 1, iy + 1),
                               grid->at(ix, iy + 1)};
          if (!(std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]) &&
                std::isfinite(v[3]))) {
            continue;
          }
          // Corners counter-clockwise: (0,0), (1,0), (1,1), (0,1); crossings on each side.
          static constexpr int cx[4] = {0, 1, 1, 0}, cy[4] = {0, 0, 1, 1};
          Vec2 hits[4];
          int n = 0;
          for (int e = 0; e < 4; ++e) {
            const double a = v[e], b = v[(e + 1) % 4];
            if ((a < level) == (b < level)) continue;
            const double t = (level - a) / (b - a);
            const int e1 = (e + 1) % 4;
            hits[n++] =
                centre(ix + cx[e] + (cx[e1] - cx[e]) * t, iy + cy[e] + (cy[e1] - cy[e]) * t);
          }
          for (int h = 0; h + 1 < n; h += 2) {
            canvas.move_to(hits[h]);
            canvas.line_to(hits[h + 1]);
            any = true;
          }
        }
      }
      if (any) {
        canvas.paint_path(style);
        ++levels;
      } else {
        cairo_new_path(cr);
      }
    }
  }
  scene.out->label = "NF to '" + scene.options.goal + "', contours " + fixed(step, 0) + " mm";
  return levels;
}

int draw_graph(Canvas& canvas, const Scene& scene, const Style& style) {
  const planning::TangentGraph graph =
      planning::load_tangent_graph(scene.bundle, scene.options.shape);
  int n = 0;
  for (const auto& [a, b] : graph.edges) {
    const Vec2 p = graph.nodes[static_cast<std::size_t>(a)].position;
    const Vec2 q = graph.nodes[static_cast<std::size_t>(b)].position;
    if (!segment_meets_box(p, q, scene.view)) continue;
    canvas.segment(p, q, style);
    ++n;
  }
  Style node = style;
  node.fill = style.stroke;
  node.line_width_px = 0.0;
  int nodes = 0;
  for (const planning::GraphNode& g : graph.nodes) {
    if (!scene.view.contains(g.position)) continue;
    canvas.dot(g.position, 1.8, node);
    ++nodes;
  }
  scene.out->label = "tangent graph (" + std::to_string(n) + " edges)";
  return n + nodes;
}

namespace {
// The docking approach into `goal` (docs/docking.md), as nav-run plans it with its default
// margins: the outline at the pre-dock pose (light) and at the goal, the approach between them
// (dashed), and a legend row saying which approach or why there is none. `to` becomes the
// pre-dock position when the goal is docked (the path leads there).
int draw_docking(Canvas& canvas, const Scene& scene, const Style& style, const geometry::Pose& goal,
                 Vec2& to) {
  const collision::CollisionWorld controller = collision::make_collision_world(
      scene.bundle, scene.options.shape, collision::kDefaultSafetyMargin_mm);
  const collision::CollisionWorld dock = collision::make_collision_world(
      scene.bundle, scene.options.shape, dwa::kDefaultDockMargin_mm);
  const std::vector<collision::CollisionWorld> roomier =
      dwa::roomier_dock_worlds(scene.bundle, scene.options.shape, dwa::kDefaultDockMargin_mm);
  const dwa::DockPlan plan = dwa::plan_dock_with_room(
      controller, roomier, dock, goal, *scene.options.from, true, scene.bundle.obstacles);
  const auto outline = [&](const geometry::Pose& at, const Style& st) {
    geometry::Polygon world;
    for (Vec2 v : scene.robot_shape.polygon) world.push_back(geometry::to_world(at, v));
    canvas.polygon(world, st);
  };
  Style at_goal = style;
  at_goal.fill = rgb(0xff006e, 0.12);
  at_goal.line_width_px = 1.2;
  std::string label;
  int n = 0;
  if (plan.kind == dwa::DockPlan::Kind::none) {
    label = "docking: none needed (it turns freely at the goal)";
  } else if (plan.kind == dwa::DockPlan::Kind::impossible) {
    at_goal.stroke = rgb(0xd00000);
    at_goal.fill = rgb(0xd00000, 0.15);
    label = "no docking: " + plan.reason;
  } else {
    Style pre = style;
    pre.stroke = rgb(0xff006e, 0.6);
    pre.fill = rgb(0xff006e, 0.04);
    pre.line_width_px = 0.9;
    outline(plan.predock, pre);
    Style line = style;
    line.dash_px = {6.0, 4.0};
    line.line_width_px = 1.6;
    canvas.begin_path();
    canvas.move_to(plan.predock.position());
    for (const dwa::DockSegment& segment :
         plan.via ? std::vector{plan.outer, plan.inner()} : std::vector{plan.inner()}) {
      for (double s_mm = segment.length_mm; s_mm > 0.0; s_mm -= 10.0) {
        canvas.line_to(dwa::approach_pose(segment, s_mm).position());
      }
      canvas.line_to(segment.entry.position());
    }
    canvas.paint_path(line);
    if (plan.via) {  // the outline where it turns at the junction
      outline(plan.outer.entry, pre);
      ++n;
    }
    Style dot = style;
    dot.fill = style.stroke;
    dot.stroke = {1, 1, 1, 1};
    canvas.dot(plan.predock.position(), 3.5, dot);
    to = plan.predock.position();
    const double turn_deg = std::abs(geometry::wrap_angle(goal.theta_rad - plan.entry.theta_rad)) *
                            180.0 / 3.14159265358979323846;
    label = std::string("docking ") + (plan.reverse() ? "in reverse" : "forward") + ", " +
            (plan.curvature_per_mm == 0.0
                 ? std::string("straight")
                 : "arc r " + fixed(1.0 / std::abs(plan.curvature_per_mm), 0) + " mm") +
            ", " + fixed(plan.total_mm(), 0) + " mm from the pre-dock pose" +
            (plan.via ? ", with a turn on the spot after " + fixed(plan.outer.length_mm, 0) +
                            " mm (" + (plan.outer.reverse ? "in reverse" : "forward") + " to there)"
                      : std::string()) +
            (turn_deg > 0.5 ? ", then a " + fixed(turn_deg, 0) + " deg turn" : std::string());
    n += 3;
  }
  outline(goal, at_goal);
  scene.out->rows.push_back({label, at_goal, Swatch::area});
  return n + 1;
}
}  // namespace

int draw_path(Canvas& canvas, const Scene& scene, const Style& style) {
  if (!scene.options.from || !scene.options.to) {
    scene.out->label = "path (needs --from, --to)";
    return 0;
  }
  int docking = 0;
  Vec2 to = *scene.options.to;
  if (scene.options.to_heading_rad) {
    const geometry::Pose goal{to.x, to.y, *scene.options.to_heading_rad};
    docking = draw_docking(canvas, scene, style, goal, to);
  }
  const planning::TangentGraph graph =
      planning::load_tangent_graph(scene.bundle, scene.options.shape);
  planning::PathPlanner planner(graph, scene.expanded.radius_mm);
  const planning::PathResult path = planner.plan(*scene.options.from, to);
  Style end = style;
  end.fill = style.stroke;
  end.stroke = {1, 1, 1, 1};
  end.line_width_px = 1.2;
  if (!path) {
    scene.out->label = std::string("path: ") + planning::to_string(path.status);
    canvas.dot(*scene.options.from, 4.0, end);
    canvas.dot(to, 4.0, end);
    return 2 + docking;
  }
  canvas.begin_path();
  canvas.move_to(path.waypoints.front());
  for (Vec2 w : path.waypoints.subspan(1)) canvas.line_to(w);
  canvas.paint_path(style);
  Style bend = style;
  bend.fill = {1, 1, 1, 1};
  bend.line_width_px = 1.2;
  for (std::size_t i = 0; i < path.waypoints.size(); ++i) {
    const bool last = i == 0 || i + 1 == path.waypoints.size();
    canvas.dot(path.waypoints[i], last ? 4.0 : 2.6, last ? end : bend);
  }
  scene.out->label = "path " + fixed(path.length_mm, 0) + " mm";
  return 1 + static_cast<int>(path.waypoints.size()) + docking;
}

}  // namespace nav::render
