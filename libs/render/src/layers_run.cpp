// The trajectory of a nav-run --log file over the map (paper Fig. 5): the true path coloured by
// speed, the dead-reckoned path dashed, the robot outline every N cycles, the opponent's track.

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "layers.hpp"
#include "nav/geometry/polygon.hpp"

namespace nav::render {

using geometry::Vec2;

int speed_bin(double speed_mm_s, double max_speed_mm_s) {
  if (!(max_speed_mm_s > 0.0)) return 0;
  const double t = std::abs(speed_mm_s) / max_speed_mm_s;
  return std::clamp(static_cast<int>(std::floor(t * kSpeedBins)), 0, kSpeedBins - 1);
}

int draw_trajectory(Canvas& canvas, const Scene& scene, const Style& style) {
  if (!scene.options.trajectory) {
    scene.out->label = "trajectory (needs --trajectory)";
    return 0;
  }
  const std::vector<TrajectoryRow>& rows = scene.options.trajectory->rows;
  const double vmax = scene.bundle.map.robot.max_wheel_speed_mm_s;
  auto speed = [](const TrajectoryRow& r) { return 0.5 * (r.v_left_mm_s + r.v_right_mm_s); };
  int n = 0;

  // Robot outlines first, under the paths: every `every` rows and at the last one.
  Style outline = style;
  outline.stroke = rgb(0x7b2cbf, 0.55);
  outline.fill = rgb(0x7b2cbf, 0.05);
  outline.line_width_px = 0.8;
  const int every = std::max(1, scene.options.every);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (i % static_cast<std::size_t>(every) != 0 && i + 1 != rows.size()) continue;
    const map::RobotShape* shape = rows[i].shape.empty()
                                       ? &scene.robot_shape
                                       : scene.bundle.map.robot.find_shape(rows[i].shape);
    if (shape == nullptr) shape = &scene.robot_shape;  // checked in resolve()
    geometry::Polygon world;
    for (Vec2 v : shape->polygon) world.push_back(geometry::to_world(rows[i].pose, v));
    canvas.polygon(world, outline);
    ++n;
  }

  // Opponent track.
  bool opp_open = false;
  canvas.begin_path();
  for (const TrajectoryRow& r : rows) {
    if (!r.opponent) {
      opp_open = false;  // a gap in the track
      continue;
    }
    if (!opp_open) {
      canvas.move_to(*r.opponent);
      opp_open = true;
    } else {
      canvas.line_to(*r.opponent);
    }
  }
  const bool has_opponent =
      std::any_of(rows.begin(), rows.end(), [](const TrajectoryRow& r) { return r.opponent; });
  if (has_opponent) {
    canvas.paint_path({rgb(0xf77f00), 2.0, {}, {1.0, 3.5}});
    ++n;
  } else {
    cairo_new_path(canvas.cairo());
  }

  // Dead-reckoned path, dashed.
  if (rows.front().est) {
    canvas.begin_path();
    canvas.move_to(rows.front().est->position());
    for (const TrajectoryRow& r : rows) {
      if (r.est) canvas.line_to(r.est->position());
    }
    canvas.paint_path({rgb(0x333333, 0.9), 1.0, {}, {4.0, 3.0}});
    ++n;
  }

  // True path: one stroke per run of rows in the same speed bin.
  Style run = style;
  std::size_t i = 0;
  while (i + 1 < rows.size()) {
    const int bin = speed_bin(speed(rows[i + 1]), vmax);
    canvas.begin_path();
    canvas.move_to(rows[i].pose.position());
    std::size_t j = i + 1;
    canvas.line_to(rows[j].pose.position());
    while (j + 1 < rows.size() && speed_bin(speed(rows[j + 1]), vmax) == bin) {
      ++j;
      canvas.line_to(rows[j].pose.position());
    }
    run.stroke = speed_colour((bin + 0.5) / kSpeedBins);
    canvas.paint_path(run);
    ++n;
    i = j;
  }
  char label[96];
  std::snprintf(label, sizeof label, "run: %zu cycles, speed 0-%.0f mm/s", rows.size(), vmax);
  scene.out->label = label;
  return n;
}

}  // namespace nav::render
