#include "nav/cli/nav_render.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <ostream>
#include <sstream>

#include "nav/cli/exit_code.hpp"
#include "nav/core/error.hpp"
#include "nav/geometry/parse.hpp"
#include "nav/map/bundle.hpp"
#include "nav/render/render.hpp"
#include "tool.hpp"

namespace nav::cli {
namespace {

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(text);
  while (std::getline(in, item, sep)) out.push_back(item);
  if (!text.empty() && text.back() == sep) out.emplace_back();
  return out;
}

std::vector<std::string> parse_layers(const std::string& text) {
  if (text.empty()) return {};
  if (text == "all") {
    std::vector<std::string> all;
    for (const render::LayerInfo& l : render::available_layers()) all.push_back(l.name);
    return all;
  }
  return split(text, ',');
}

geometry::Box parse_view(const std::string& text) {
  const auto v = geometry::parse_numbers(text, 4);
  if (!v || !((*v)[0] < (*v)[2] && (*v)[1] < (*v)[3])) {
    throw Error("--view '" + text + "': expected X0,Y0,X1,Y1 in mm with X0 < X1 and Y0 < Y1");
  }
  return {{(*v)[0], (*v)[1]}, {(*v)[2], (*v)[3]}};
}

// "X,Y" in mm, or the position of a named goal.
geometry::Vec2 point_or_goal(const std::string& option, const std::string& text,
                             const map::Bundle& bundle) {
  if (const auto p = geometry::try_parse_point(text)) return *p;
  for (const map::Goal& g : bundle.map.goals) {
    if (g.name == text) return g.pose.position();
  }
  std::string names;
  for (const map::Goal& g : bundle.map.goals) names += (names.empty() ? "" : ", ") + g.name;
  throw Error(option + " '" + text + "': expected X,Y in mm or a goal name (" + names + ")");
}

std::string layer_help() {
  std::string s =
      "layers to draw, comma-separated, or 'all'; they are drawn bottom to top in this order "
      "whatever the order given:";
  std::string defaults;
  for (const render::LayerInfo& l : render::available_layers()) {
    s += "\n  " + l.name + ": " + l.description;
    if (l.in_default) defaults += (defaults.empty() ? "" : ",") + l.name;
  }
  return s + "\ndefault: " + defaults;
}

}  // namespace

int run_render(const RenderCliOptions& options, std::ostream& out, std::ostream& err) {
  return guarded("nav-render", err, [&] {
    if (!render::format_from_path(options.output_path)) {
      throw Error("-o '" + options.output_path + "': the output must end in .svg or .png");
    }
    render::RenderOptions ro;
    ro.layers = parse_layers(options.layers);
    const auto kind = render::parse_view_kind(options.view_kind);
    if (!kind) {
      throw Error("--view-kind '" + options.view_kind + "': expected map, collision or samples");
    }
    ro.view_kind = *kind;
    const bool explicit_layers = !options.layers.empty() && options.layers != "all";
    auto named = [&](const char* layer) {
      return explicit_layers &&
             std::find(ro.layers.begin(), ro.layers.end(), layer) != ro.layers.end();
    };
    if (named("path") && (options.from.empty() || options.to.empty())) {
      throw Error("the path layer needs --from X,Y and --to X,Y (mm, or goal names)");
    }
    if (named("nf") && options.goal.empty()) throw Error("the nf layer needs --goal NAME");
    if (named("trajectory") && options.trajectory.empty()) {
      throw Error("the trajectory layer needs --trajectory LOG.csv (from nav-run --log)");
    }
    if (named("arc") && ro.view_kind != render::ViewKind::collision) {
      throw Error("the arc layer belongs to --view-kind collision");
    }
    if (ro.view_kind != render::ViewKind::map) {
      if (options.pose.empty() || options.wheels.empty()) {
        throw Error("--view-kind " + options.view_kind +
                    " needs --pose X,Y,DEG and --wheels VL,VR (mm/s)");
      }
      ro.probe_pose = geometry::parse_pose(options.pose, "--pose");
      const auto w = geometry::parse_numbers(options.wheels, 2);
      if (!w) throw Error("--wheels '" + options.wheels + "': expected VL,VR (mm/s)");
      ro.wheel_left_mm_s = (*w)[0];
      ro.wheel_right_mm_s = (*w)[1];
    }
    if (ro.view_kind == render::ViewKind::collision && !options.px_per_mm_given &&
        options.view.empty()) {
      ro.fit_px = 1000.0;
    }
    if (options.every < 1)
      throw Error("--every " + std::to_string(options.every) + ": expected >= 1");
    ro.every = options.every;
    ro.goal = options.goal;
    ro.sampling = options.sampling;
    ro.ranking = options.ranking;
    ro.resolution = options.resolution;
    ro.shape = options.shape;
    for (const std::string& r : options.robot_at) {
      ro.robots.push_back({geometry::parse_pose(r, "--robot-at"), ""});
    }
    if (!options.view.empty()) ro.view_mm = parse_view(options.view);
    ro.px_per_mm = options.px_per_mm;
    ro.decorations = !options.bare;
    render::validate_options(ro);  // usage errors before the (slower) bundle read
    if (!options.trajectory.empty()) ro.trajectory = trajectory::read_csv(options.trajectory);
    const map::Bundle bundle = map::read_bundle(options.bundle_dir);
    if (!options.from.empty()) ro.from = point_or_goal("--from", options.from, bundle);
    if (!options.to.empty()) {
      // X,Y,DEG or a goal with a heading: the path layer draws the docking approach too.
      if (const auto pose = geometry::try_parse_pose(options.to)) {
        ro.to = pose->position();
        ro.to_heading_rad = pose->theta_rad;
      } else {
        ro.to = point_or_goal("--to", options.to, bundle);
        for (const map::Goal& g : bundle.map.goals) {
          if (g.name == options.to) ro.to_heading_rad = g.pose.theta_rad;
        }
      }
    }
    render::render_to_file(bundle, ro, options.output_path);
    out << "wrote " << options.output_path << "\n";
    return ExitCode::ok;
  });
}

int nav_render_main(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  CLI::App app{
      "nav-render: draw a bundle (from nav-map build) as an SVG or PNG debug picture, with a "
      "legend, a scale bar and table coordinates in mm (x right, y up, origin at a table "
      "corner). Same inputs, same bytes.\n"
      "Exit codes: 0 done, 2 bad input or usage.",
      "nav-render"};
  RenderCliOptions o;
  app.add_option("BUNDLE", o.bundle_dir, "bundle directory written by nav-map build")->required();
  app.add_option("-o,--output", o.output_path,
                 "picture to write; the format follows the extension: .svg or .png. Written "
                 "atomically (a failed render leaves no partial file)")
      ->required();
  app.add_option("--layers", o.layers, layer_help());
  app.add_option("--shape", o.shape,
                 "robot shape whose expanded obstacles (expanded, circumscribed, boxes) and "
                 "outline (robot) are drawn")
      ->capture_default_str();
  app.add_option("--robot-at", o.robot_at,
                 "X,Y,DEG: draw the robot shape with its fulcrum at (X mm, Y mm), heading DEG "
                 "degrees counter-clockwise from +x; repeatable. Without it the robot layer "
                 "draws the robot at every goal")
      ->allow_extra_args(false);
  app.add_option("--view", o.view,
                 "X0,Y0,X1,Y1: show only this table rectangle, in mm (default: the whole table)");
  app.add_option("--px-per-mm", o.px_per_mm,
                 "scale in pixels per mm, in (0, 20]: PNG pixels, or SVG CSS px (the SVG has "
                 "the PNG's layout). Line widths and text grow with the picture")
      ->capture_default_str();
  app.add_option("--from", o.from,
                 "X,Y (mm) or a goal name: start of the path layer's tangent-graph query");
  app.add_option("--to", o.to,
                 "X,Y (mm), X,Y,DEG or a goal name: end of the path layer's query; with a "
                 "heading (DEG, or the goal's) it also draws the docking approach nav-run "
                 "would take (pre-dock pose, approach, outline at the goal) or why there is "
                 "none (docs/docking.md)");
  app.add_option("--goal", o.goal,
                 "goal name: the nf layer's navigation function, and the samples view's goal");
  app.add_option("--trajectory", o.trajectory,
                 "LOG.csv written by nav-run --log: drawn by the trajectory layer (added to the "
                 "layers when --layers is not given)");
  app.add_option("--every", o.every,
                 "trajectory layer: the robot outline every N log rows (and at the last)")
      ->capture_default_str();
  app.add_option("--view-kind", o.view_kind,
                 "map: the table with the layers; collision: the three-step collision check of "
                 "the arc of --wheels at --pose (paper Fig. 1), zoomed on it unless --view is "
                 "given; samples: one controller cycle's samples in wheel-speed space (paper "
                 "Figs. 2-3) for --sampling, towards --goal")
      ->capture_default_str();
  app.add_option("--pose", o.pose, "X,Y,DEG: the robot's pose for the collision and samples views");
  app.add_option("--wheels", o.wheels,
                 "VL,VR: wheel speeds in mm/s (collision: the arc they drive; samples: the "
                 "current speeds the dynamic window is centred on)");
  app.add_option("--sampling", o.sampling,
                 "samples view: grid, radial, stochastic-grid, stochastic-radial, or all (a 2 x 2 "
                 "panel)")
      ->capture_default_str();
  app.add_option("--ranking", o.ranking, "samples view: dwa or gdwa-rhc (needs the goal's NF)")
      ->capture_default_str();
  app.add_option("--resolution", o.resolution,
                 "samples view: window resolution N (grid N x N; rays spaced alike), 2 ... 200")
      ->capture_default_str();
  app.add_flag("--bare", o.bare,
               "only the table and the layers: no frame, coordinate ticks, scale bar, title or "
               "legend");
  if (const auto rc = parse_command_line(app, argc, argv, out, err)) return *rc;
  o.px_per_mm_given = app.count("--px-per-mm") > 0;
  if (!o.trajectory.empty() && o.layers.empty()) {
    std::string layers;
    for (const std::string& l : render::default_layers()) {
      if (l != "robot") layers += l + ",";  // the trajectory draws the robot along the way
    }
    o.layers = layers + "trajectory";
  }
  return run_render(o, out, err);
}

}  // namespace nav::cli
