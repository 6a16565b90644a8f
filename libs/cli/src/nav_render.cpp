#include "nav/cli/nav_render.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <optional>
#include <ostream>
#include <sstream>

#include "nav/cli/nav_map.hpp"
#include "nav/core/error.hpp"
#include "nav/map/bundle.hpp"
#include "nav/render/render.hpp"

namespace nav::cli {
namespace {

constexpr int code(ExitCode c) { return static_cast<int>(c); }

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

// Exactly `count` finite comma-separated numbers, or nullopt.
std::optional<std::vector<double>> parse_numbers(const std::string& text, std::size_t count) {
  const std::vector<std::string> parts = split(text, ',');
  if (parts.size() != count) return std::nullopt;
  std::vector<double> v;
  for (const std::string& p : parts) {
    std::size_t used = 0;
    double x = 0.0;
    try {
      x = std::stod(p, &used);
    } catch (const std::exception&) {
      return std::nullopt;
    }
    if (used != p.size() || !std::isfinite(x)) return std::nullopt;
    v.push_back(x);
  }
  return v;
}

render::RobotAt parse_robot_at(const std::string& text) {
  const auto v = parse_numbers(text, 3);
  if (!v) throw Error("--robot-at '" + text + "': expected X,Y,DEG (mm, mm, degrees)");
  return {{(*v)[0], (*v)[1], (*v)[2] * std::numbers::pi / 180.0}, ""};
}

geometry::Box parse_view(const std::string& text) {
  const auto v = parse_numbers(text, 4);
  if (!v || !((*v)[0] < (*v)[2] && (*v)[1] < (*v)[3])) {
    throw Error("--view '" + text + "': expected X0,Y0,X1,Y1 in mm with X0 < X1 and Y0 < Y1");
  }
  return {{(*v)[0], (*v)[1]}, {(*v)[2], (*v)[3]}};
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
  try {
    if (!render::format_from_path(options.output_path)) {
      throw Error("-o '" + options.output_path + "': the output must end in .svg or .png");
    }
    render::RenderOptions ro;
    ro.layers = parse_layers(options.layers);
    ro.shape = options.shape;
    for (const std::string& r : options.robot_at) ro.robots.push_back(parse_robot_at(r));
    if (!options.view.empty()) ro.view_mm = parse_view(options.view);
    ro.px_per_mm = options.px_per_mm;
    ro.decorations = !options.bare;
    render::validate_options(ro);  // usage errors before the (slower) bundle read
    const map::Bundle bundle = map::read_bundle(options.bundle_dir);
    render::render_to_file(bundle, ro, options.output_path);
    out << "wrote " << options.output_path << "\n";
    return code(ExitCode::ok);
  } catch (const Error& e) {
    if (e.where().file.empty()) err << "nav-render: error: ";
    err << e.what() << "\n";
  } catch (const std::exception& e) {
    err << "nav-render: error: " << e.what() << "\n";
  }
  return code(ExitCode::bad_input);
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
  app.add_flag("--bare", o.bare,
               "only the table and the layers: no frame, coordinate ticks, scale bar, title or "
               "legend");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e, out, err);
    return rc == 0 ? code(ExitCode::ok) : code(ExitCode::bad_input);
  }
  return run_render(o, out, err);
}

}  // namespace nav::cli
