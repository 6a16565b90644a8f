// The sampling patterns of one controller cycle in wheel-speed space (paper Figs. 2-3): for each
// sampler, nav::dwa::Controller::cycle at the given pose and wheel speeds, then its samples()
// drawn over the dynamic window (zoomed), with the search square +-vmax in an overview.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <numbers>

#include "canvas.hpp"
#include "nav/core/error.hpp"
#include "nav/dwa/controller.hpp"
#include "nav/dwa/grid_field.hpp"
#include "nav/planning/artefacts.hpp"
#include "nav/planning/nav_function.hpp"
#include "nav/planning/path_planner.hpp"
#include "views.hpp"

namespace nav::render {

using geometry::Box;
using geometry::Vec2;

namespace {

constexpr Rgba kInk = rgb(0x333333);
constexpr Rgba kFaint = rgb(0x777777);
constexpr Rgba kSearch = rgb(0xeef2f7);
constexpr Rgba kWindowFill = rgb(0xffd166, 0.28);
constexpr Rgba kWindowLine = rgb(0xe09f3e);
constexpr Rgba kAdmissible = rgb(0x2a9d8f);
constexpr Rgba kRejected = rgb(0xd62828);
constexpr Rgba kChosen = rgb(0xffbe0b);

// Panel layout at ui scale 1 (a 0.3 px/mm picture).
constexpr double kPlotPx = 380.0, kInsetPx = 150.0, kPadPx = 16.0, kTitlePx = 46.0, kAxisPx = 34.0;

using dwa::GridField;

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

std::vector<std::string> samplers_of(const RenderOptions& o) {
  if (o.sampling == "all") return {"grid", "radial", "stochastic-grid", "stochastic-radial"};
  if (!dwa::parse_sampler_kind(o.sampling)) {
    throw Error("--sampling '" + o.sampling +
                "': expected grid, radial, stochastic-grid, stochastic-radial or all");
  }
  return {o.sampling};
}

SamplesLayout samples_layout(const RenderOptions& o) {
  SamplesLayout l;
  l.ui = std::clamp(o.px_per_mm / 0.3, 0.5, 6.0);
  const std::size_t n = o.sampling == "all" ? 4 : 1;
  l.cols = n == 4 ? 2 : 1;
  l.rows = n == 4 ? 2 : 1;
  const double deco = o.decorations ? 1.0 : 0.0;
  l.panel_w_px = (kPadPx + deco * kAxisPx + kPlotPx + deco * (kPadPx + kInsetPx) + kPadPx) * l.ui;
  l.panel_h_px = (kPadPx + deco * kTitlePx + kPlotPx + deco * kAxisPx + kPadPx) * l.ui;
  l.width_px = static_cast<int>(std::ceil(l.cols * l.panel_w_px));
  l.height_px = static_cast<int>(std::ceil(l.rows * l.panel_h_px + deco * 30.0 * l.ui));
  return l;
}

void draw_samples_view(cairo_t* cr, const map::Bundle& bundle, const RenderOptions& o,
                       const SamplesLayout& l, RenderInfo* info) {
  const map::Robot& robot = bundle.map.robot;
  const double u = l.ui, vmax = robot.max_wheel_speed_mm_s;
  const map::Goal* goal = nullptr;
  for (const map::Goal& g : bundle.map.goals) {
    if (g.name == o.goal) goal = &g;
  }
  // Where the ranking steers: the tangent-graph waypoint towards the goal, switched as nav-run
  // switches it; and the world nav-run checks (the outline grown by its safety margin).
  const planning::TangentGraph graph = planning::load_tangent_graph(bundle, o.shape);
  planning::PathPlanner planner(graph, bundle.find_shape(o.shape)->radius_mm);
  const planning::PathResult path = planner.plan(o.probe_pose.position(), goal->pose.position());
  std::size_t target_index = 1;
  if (path && path.waypoints.size() > 1) {
    target_index =
        planning::next_waypoint(path.waypoints, 1, o.probe_pose.position(), o.waypoint_switch_mm);
  }
  const Vec2 target =
      path && path.waypoints.size() > 1 ? path.waypoints[target_index] : goal->pose.position();
  const bool last_leg = !path || target_index + 1 >= path.waypoints.size();
  GridField field;
  field.grid = bundle.find_nav_grid(o.goal, o.shape);
  const collision::CollisionWorld world =
      collision::make_collision_world(bundle, o.shape, o.safety_margin_mm);
  const dwa::RobotLimits limits{
      robot.wheel_base_mm, {vmax, robot.max_wheel_accel_mm_s2}, robot.cycle_s};

  set_source(cr, rgb(0xffffff));
  cairo_paint(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  // A Canvas only for text (fixed font options) and paths in device px.
  const Box unit{{0, 0}, {1, 1}};
  Canvas text(cr, unit, {0, 0}, 1.0, u);
  const auto stroke = [&](Rgba c, double w_px, std::vector<double> dash = {}) {
    set_source(cr, c);
    cairo_set_line_width(cr, w_px * u);
    for (double& d : dash) d *= u;
    cairo_set_dash(cr, dash.data(), static_cast<int>(dash.size()), 0.0);
    cairo_stroke(cr);
  };
  const auto fill = [&](Rgba c) {
    set_source(cr, c);
    cairo_fill(cr);
  };

  const std::vector<std::string> kinds = samplers_of(o);
  for (std::size_t k = 0; k < kinds.size(); ++k) {
    dwa::ControllerParams params;
    params.ranking = *dwa::parse_ranking(o.ranking);
    params.sampler.kind = *dwa::parse_sampler_kind(kinds[k]);
    params.sampler.resolution = o.resolution;
    // The view shows the sampling: no turn-in-place-first shortcut (nav-run's default) here.
    params.turn_first_threshold_rad = std::numeric_limits<double>::infinity();
    dwa::Controller controller(world, limits, params);
    dwa::CycleInput in;
    in.pose = o.probe_pose;
    in.measured = {o.wheel_left_mm_s, o.wheel_right_mm_s};
    in.target = target;
    in.stop_at_target = last_leg;
    in.field = field.grid != nullptr ? &field : nullptr;
    const dwa::CycleResult res = controller.cycle(in);
    const std::span<const dwa::Sample> samples = controller.samples();
    const dwa::DynamicWindow& w = res.window;

    // ---- panel geometry: the zoom on the window, square, with a margin
    const double px0 = static_cast<double>(k % 2 == 1 && l.cols == 2) * l.panel_w_px;
    const double py0 = static_cast<double>(k >= 2) * l.panel_h_px;
    const double deco = o.decorations ? 1.0 : 0.0;
    const Vec2 plot_tl{px0 + (kPadPx + deco * kAxisPx) * u, py0 + (kPadPx + deco * kTitlePx) * u};
    const double plot_px = kPlotPx * u;
    const double span = std::max({w.left_span_mm_s(), w.right_span_mm_s(), 20.0}) * 1.3;
    const Vec2 mid{(w.left_min_mm_s + w.left_max_mm_s) / 2,
                   (w.right_min_mm_s + w.right_max_mm_s) / 2};
    SamplesPanelInfo panel;
    panel.sampler = kinds[k];
    panel.status = dwa::to_string(res.status);
    panel.px_per_mm_s = plot_px / span;
    panel.origin_px = {plot_tl.x + plot_px / 2 - mid.x * panel.px_per_mm_s,
                       plot_tl.y + plot_px / 2 + mid.y * panel.px_per_mm_s};
    const auto dev = [&](double vl, double vr) { return panel.to_device(vl, vr); };
    const Box zoom{{mid.x - span / 2, mid.y - span / 2}, {mid.x + span / 2, mid.y + span / 2}};

    cairo_save(cr);
    cairo_rectangle(cr, plot_tl.x, plot_tl.y, plot_px, plot_px);
    cairo_clip(cr);
    // The search space (+-vmax square) within the zoom.
    const Vec2 s0 = dev(std::max(-vmax, zoom.min.x), std::min(vmax, zoom.max.y));
    const Vec2 s1 = dev(std::min(vmax, zoom.max.x), std::max(-vmax, zoom.min.y));
    cairo_rectangle(cr, s0.x, s0.y, std::max(0.0, s1.x - s0.x), std::max(0.0, s1.y - s0.y));
    fill(kSearch);
    // Axes (v_l = 0, v_r = 0), then straight (v_l = v_r) and turn in place (v_l = -v_r), where
    // they cross the zoom.
    panel.zoom_mm_s = zoom;
    const double far = 2 * vmax + span;
    const auto guide = [&](Vec2 p, Vec2 q, double width, std::vector<double> dash) {
      const Vec2 a = dev(p.x, p.y), b = dev(q.x, q.y);
      cairo_move_to(cr, a.x, a.y);
      cairo_line_to(cr, b.x, b.y);
      stroke(rgb(0x999999), width, std::move(dash));
    };
    if (zoom.min.x <= 0 && zoom.max.x >= 0) guide({0, zoom.min.y}, {0, zoom.max.y}, 0.8, {});
    if (zoom.min.y <= 0 && zoom.max.y >= 0) guide({zoom.min.x, 0}, {zoom.max.x, 0}, 0.8, {});
    if (std::max(zoom.min.x, zoom.min.y) <= std::min(zoom.max.x, zoom.max.y)) {
      guide({-far, -far}, {far, far}, 0.7, {3.0, 3.0});
    }
    if (std::max(zoom.min.x, -zoom.max.y) <= std::min(zoom.max.x, -zoom.min.y)) {
      guide({-far, far}, {far, -far}, 0.7, {3.0, 3.0});
    }
    // The dynamic window.
    const Vec2 w0 = dev(w.left_min_mm_s, w.right_max_mm_s),
               w1 = dev(w.left_max_mm_s, w.right_min_mm_s);
    cairo_rectangle(cr, w0.x, w0.y, w1.x - w0.x, w1.y - w0.y);
    set_source(cr, kWindowFill);
    cairo_fill_preserve(cr);
    stroke(kWindowLine, 1.4);
    // Radial samplers: each ray from the origin through its samples.
    std::map<int, dwa::WheelSpeeds> ray_ends;  // each ray's fastest sample
    for (const dwa::Sample& s : samples) {
      if (s.ray < 0) continue;
      auto it = ray_ends.find(s.ray);
      const double n = std::hypot(s.speeds.left_mm_s, s.speeds.right_mm_s);
      if (it == ray_ends.end() || n > std::hypot(it->second.left_mm_s, it->second.right_mm_s)) {
        ray_ends[s.ray] = s.speeds;
      }
    }
    int rays = 0;
    for (const auto& [ray, s] : ray_ends) {
      const double n = std::hypot(s.left_mm_s, s.right_mm_s);
      if (n <= 0.0) continue;
      const Vec2 o0 = dev(0, 0);
      const Vec2 o1 = dev(s.left_mm_s / n * far, s.right_mm_s / n * far);
      cairo_move_to(cr, o0.x, o0.y);
      cairo_line_to(cr, o1.x, o1.y);
      stroke(rgb(0x8d99ae, 0.55), 0.6);
      ++rays;
    }
    // Examined samples: admissible filled, rejected hollow red; checked ones ringed darker.
    for (const dwa::Sample& s : samples) {
      const Vec2 d = dev(s.speeds.left_mm_s, s.speeds.right_mm_s);
      cairo_new_sub_path(cr);
      cairo_arc(cr, d.x, d.y, (s.own_check ? 2.6 : 2.0) * u, 0, 2 * std::numbers::pi);
      if (s.admissible) {
        set_source(cr, kAdmissible);
        if (s.own_check) {
          cairo_fill_preserve(cr);
          stroke(rgb(0x14532d), 0.7);
        } else {
          cairo_fill(cr);
        }
      } else {
        set_source(cr, rgb(0xffffff));
        cairo_fill_preserve(cr);
        stroke(kRejected, 0.9);
      }
    }
    // The current wheel speeds (a cross) and the chosen sample (a ring).
    const Vec2 c = dev(o.wheel_left_mm_s, o.wheel_right_mm_s);
    const double cs = 5.0 * u;
    cairo_move_to(cr, c.x - cs, c.y);
    cairo_line_to(cr, c.x + cs, c.y);
    cairo_move_to(cr, c.x, c.y - cs);
    cairo_line_to(cr, c.x, c.y + cs);
    stroke(rgb(0x111111), 1.3);
    if (res.chosen >= 0) {
      const dwa::WheelSpeeds s = samples[static_cast<std::size_t>(res.chosen)].speeds;
      panel.has_chosen = true;
      panel.chosen_left_mm_s = s.left_mm_s;
      panel.chosen_right_mm_s = s.right_mm_s;
      const Vec2 d = dev(s.left_mm_s, s.right_mm_s);
      cairo_arc(cr, d.x, d.y, 6.0 * u, 0, 2 * std::numbers::pi);
      set_source(cr, kChosen);
      cairo_fill_preserve(cr);
      stroke(rgb(0x111111), 1.6);
    }
    cairo_restore(cr);
    panel.examined = res.stats.examined;
    panel.admissible = res.stats.admissible;
    panel.checks = res.stats.checks;

    if (o.decorations) {
      // Frame, axis labels at the window's edges, title.
      cairo_rectangle(cr, plot_tl.x, plot_tl.y, plot_px, plot_px);
      stroke(kInk, 1.0);
      const double bottom = plot_tl.y + plot_px;
      for (double v : {w.left_min_mm_s, w.left_max_mm_s}) {
        const double x = dev(v, 0).x;
        cairo_move_to(cr, x, bottom);
        cairo_line_to(cr, x, bottom + 5 * u);
        stroke(kInk, 0.8);
        text.device_text({x, bottom + 16 * u}, number(std::round(v)), 9.0, kInk, Anchor::center);
      }
      for (double v : {w.right_min_mm_s, w.right_max_mm_s}) {
        const double y = dev(0, v).y;
        cairo_move_to(cr, plot_tl.x, y);
        cairo_line_to(cr, plot_tl.x - 5 * u, y);
        stroke(kInk, 0.8);
        text.device_text({plot_tl.x - 7 * u, y + 3 * u}, number(std::round(v)), 9.0, kInk,
                         Anchor::right);
      }
      text.device_text({plot_tl.x + plot_px / 2, bottom + 29 * u}, "v_left mm/s", 9.0, kFaint,
                       Anchor::center);
      text.device_text({plot_tl.x - 7 * u, plot_tl.y - 6 * u}, "v_right", 9.0, kFaint,
                       Anchor::right);
      text.device_text({plot_tl.x, py0 + (kPadPx + 14) * u}, kinds[k] + " sampler", 12.0, kInk,
                       Anchor::left, true);
      char line[160];
      std::snprintf(line, sizeof line, "%d examined, %d admissible, %d collision checks, %s",
                    panel.examined, panel.admissible, panel.checks, panel.status.c_str());
      text.device_text({plot_tl.x, py0 + (kPadPx + 30) * u}, line, 9.0, kFaint);
      if (panel.has_chosen) {
        std::snprintf(line, sizeof line, "chosen (%.0f, %.0f) mm/s, %s ranking",
                      panel.chosen_left_mm_s, panel.chosen_right_mm_s, o.ranking.c_str());
      } else {
        std::snprintf(line, sizeof line, "braking: nothing chosen, %s ranking", o.ranking.c_str());
      }
      text.device_text({plot_tl.x, py0 + (kPadPx + 42) * u}, line, 9.0, kFaint);

      // Overview: the search square +-vmax with the window in it.
      const Vec2 ins{plot_tl.x + plot_px + kPadPx * u, plot_tl.y};
      const double ipx = kInsetPx * u, iscale = ipx / (2.3 * vmax);
      const auto idev = [&](double vl, double vr) {
        return Vec2{ins.x + ipx / 2 + vl * iscale, ins.y + ipx / 2 - vr * iscale};
      };
      const Vec2 q0 = idev(-vmax, vmax), q1 = idev(vmax, -vmax);
      cairo_rectangle(cr, q0.x, q0.y, q1.x - q0.x, q1.y - q0.y);
      set_source(cr, kSearch);
      cairo_fill_preserve(cr);
      stroke(kInk, 1.0);
      Vec2 ia = idev(0, -1.1 * vmax), ib = idev(0, 1.1 * vmax);
      cairo_move_to(cr, ia.x, ia.y);
      cairo_line_to(cr, ib.x, ib.y);
      ia = idev(-1.1 * vmax, 0), ib = idev(1.1 * vmax, 0);
      cairo_move_to(cr, ia.x, ia.y);
      cairo_line_to(cr, ib.x, ib.y);
      stroke(rgb(0x999999), 0.7);
      const Vec2 iw0 = idev(w.left_min_mm_s, w.right_max_mm_s);
      const Vec2 iw1 = idev(w.left_max_mm_s, w.right_min_mm_s);
      cairo_rectangle(cr, iw0.x, iw0.y, std::max(iw1.x - iw0.x, 1.5 * u),
                      std::max(iw1.y - iw0.y, 1.5 * u));
      set_source(cr, rgb(0xffd166));
      cairo_fill_preserve(cr);
      stroke(kWindowLine, 1.0);
      const Vec2 iz0 = idev(zoom.min.x, zoom.max.y), iz1 = idev(zoom.max.x, zoom.min.y);
      cairo_rectangle(cr, iz0.x, iz0.y, iz1.x - iz0.x, iz1.y - iz0.y);
      stroke(kInk, 0.7, {2.0, 2.0});
      const double ty = ins.y + ipx + 14 * u;
      text.device_text({ins.x, ty}, "search space", 9.0, kInk, Anchor::left, true);
      text.device_text({ins.x, ty + 13 * u}, "v_l, v_r in +-" + number(vmax) + " mm/s", 9.0,
                       kFaint);
      // Key.
      double ky = ty + 36 * u;
      const auto key = [&](const std::string& label, int kind) {
        const Vec2 d{ins.x + 6 * u, ky - 3 * u};
        if (kind == 0) {
          cairo_rectangle(cr, d.x - 5 * u, d.y - 4 * u, 10 * u, 8 * u);
          set_source(cr, kWindowFill);
          cairo_fill_preserve(cr);
          stroke(kWindowLine, 1.2);
        } else if (kind == 1 || kind == 2) {
          cairo_arc(cr, d.x, d.y, 2.6 * u, 0, 2 * std::numbers::pi);
          set_source(cr, kind == 1 ? kAdmissible : rgb(0xffffff));
          cairo_fill_preserve(cr);
          stroke(kind == 1 ? rgb(0x14532d) : kRejected, 0.9);
        } else if (kind == 3) {
          cairo_arc(cr, d.x, d.y, 5.0 * u, 0, 2 * std::numbers::pi);
          set_source(cr, kChosen);
          cairo_fill_preserve(cr);
          stroke(rgb(0x111111), 1.4);
        } else {
          cairo_move_to(cr, d.x - 5 * u, d.y);
          cairo_line_to(cr, d.x + 5 * u, d.y);
          cairo_move_to(cr, d.x, d.y - 5 * u);
          cairo_line_to(cr, d.x, d.y + 5 * u);
          stroke(rgb(0x111111), 1.3);
        }
        text.device_text({ins.x + 18 * u, ky}, label, 9.0, kInk);
        ky += 16 * u;
      };
      key("dynamic window", 0);
      key("admissible", 1);
      key("not admissible", 2);
      key("chosen", 3);
      key("current speeds", 4);
      if (rays > 0) {
        text.device_text({ins.x, ky + 4 * u}, std::to_string(rays) + " rays (grey lines)", 9.0,
                         kFaint);
      }
    }
    if (info != nullptr) info->panels.push_back(panel);
  }
  if (o.decorations) {
    char title[200];
    std::snprintf(title, sizeof title,
                  "%s: one cycle at (%.0f, %.0f) mm, %.0f deg, wheels (%.0f, %.0f) mm/s, to '%s'",
                  bundle.map.name.c_str(), o.probe_pose.x_mm, o.probe_pose.y_mm,
                  o.probe_pose.theta_rad * 180.0 / std::numbers::pi, o.wheel_left_mm_s,
                  o.wheel_right_mm_s, o.goal.c_str());
    text.device_text({kPadPx * u, l.height_px - 12.0 * u}, title, 10.0, kInk);
  }
}

}  // namespace nav::render
