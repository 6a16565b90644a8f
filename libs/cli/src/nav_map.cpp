#include "nav/cli/nav_map.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <numbers>
#include <ostream>
#include <sstream>

#include "nav/core/error.hpp"
#include "nav/geometry/decompose.hpp"
#include "nav/map/build.hpp"
#include "nav/map/load.hpp"
#include "nav/map/symmetry.hpp"
#include "nav/yamlio/reader.hpp"
#include "nav_map_planning.hpp"
#include "tool.hpp"

namespace nav::cli {
namespace {

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

// Shortest round-trip text of a coordinate as written in maps (mm values are usually whole).
std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void print_summary(const map::Map& m, const std::string& path, std::ostream& out) {
  std::size_t vertices = 0, reflex = 0;
  for (const map::Obstacle& o : m.obstacles) {
    vertices += o.polygon.size();
    reflex += geometry::reflex_vertices(o.polygon).size();
  }
  out << "map '" << m.name << "' (" << path << "): ok\n";
  out << "table: " << num(m.table.width_mm) << " x " << num(m.table.height_mm)
      << " mm (4 border obstacles are added by nav-map build)\n";
  out << "obstacles: " << m.obstacles.size() << ", " << vertices << " vertices, " << reflex
      << " reflex\n";
  for (const map::Obstacle& o : m.obstacles) {
    out << "  " << o.name << ": ";
    if (o.circle) {
      out << "circle r=" << num(o.circle->radius_mm) << " mm at (" << num(o.circle->center.x)
          << ", " << num(o.circle->center.y) << ") as a " << o.circle->sides << "-gon";
    } else {
      out << "polygon, " << o.polygon.size() << " vertices, "
          << geometry::reflex_vertices(o.polygon).size() << " reflex";
    }
    out << ", area " << fixed(geometry::area(o.polygon), 0) << " mm^2\n";
  }
  const map::Robot& r = m.robot;
  out << "robot: wheel base " << num(r.wheel_base_mm)
      << " mm, wheel speed <= " << num(r.max_wheel_speed_mm_s)
      << " mm/s, wheel accel <= " << num(r.max_wheel_accel_mm_s2) << " mm/s^2, cycle "
      << num(r.cycle_s) << " s\n";
  for (const map::RobotShape& s : r.shapes) {
    out << "  shape " << s.name << ": " << s.polygon.size() << " vertices, circumcircle radius "
        << fixed(s.circumradius_mm(), 2) << " mm about the fulcrum\n";
  }
  out << "goals: " << m.goals.size() << "\n";
  for (const map::Goal& g : m.goals) {
    out << "  " << g.name << ": (" << num(g.pose.x_mm) << ", " << num(g.pose.y_mm) << ") "
        << num(g.pose.theta_rad * 180.0 / std::numbers::pi) << " deg\n";
  }
  if (m.symmetry) {
    // The loader refuses a map whose symmetry does not hold; this counts what it matched.
    const map::SymmetryCheck check = map::check_symmetry(m);
    const map::Symmetry& s = *m.symmetry;
    out << "symmetry: holds across " << map::to_string(s.axis) << " = " << num(s.at_mm)
        << " mm: " << check.pairs.size()
        << (check.pairs.size() == 1 ? " mirrored pair, " : " mirrored pairs, ")
        << check.on_axis.size() << " on the axis, one-sided: ";
    if (s.one_sided.empty()) out << "none";
    for (std::size_t i = 0; i < s.one_sided.size(); ++i) {
      out << (i == 0 ? "" : ", ") << s.one_sided[i];
    }
    out << "\n";
  }
}

geometry::DecompositionMethod method_or_throw(const std::string& name) {
  const auto m = geometry::parse_decomposition_method(name);
  if (!m) {
    throw Error("unknown --decomposition '" + name +
                "': expected keil-snoeyink, cgal-optimal or hertel-mehlhorn");
  }
  return *m;
}

const char* kDecompositionHelp =
    "convex decomposition: keil-snoeyink (minimum pieces, exact predicates; default), "
    "cgal-optimal (CGAL's Greene O(n^4) reference) or hertel-mehlhorn (fast, at most 4x the "
    "minimum)";

}  // namespace

int run_decompose(const DecomposeOptions& options, std::ostream& out, std::ostream& err) {
  return guarded("nav-map", err, [&] {
    const geometry::DecompositionMethod method = method_or_throw(options.method);
    const map::Map m = map::load_map_file(options.map_path);
    nlohmann::json obstacles = nlohmann::json::array();
    for (const map::Obstacle& o : m.obstacles) {
      const auto pieces = geometry::decompose_convex(o.polygon, method);
      if (options.json) {
        nlohmann::json js = nlohmann::json::array();
        for (const auto& p : pieces) {
          nlohmann::json pj = nlohmann::json::array();
          for (const auto& v : p) pj.push_back({v.x, v.y});
          js.push_back(std::move(pj));
        }
        obstacles.push_back({{"name", o.name}, {"pieces", std::move(js)}});
      } else {
        out << o.name << ": " << o.polygon.size() << " vertices, "
            << geometry::reflex_vertices(o.polygon).size() << " reflex -> " << pieces.size()
            << (pieces.size() == 1 ? " piece\n" : " pieces\n");
      }
    }
    if (options.json) {
      out << nlohmann::json{{"map", m.name}, {"method", options.method}, {"obstacles", obstacles}}
                 .dump()
          << "\n";
    }
    return code(ExitCode::ok);
  });
}

int run_build(const BuildOptions& options, std::ostream& out, std::ostream& err) {
  return guarded("nav-map", err, [&] {
    // Every option first: a usage error must not wait for the (slow) build.
    method_or_throw(options.method);
    if (!(options.max_overshoot_mm > 0.0)) {
      throw Error("--max-overshoot-mm must be positive");
    }
    if (!(options.resolution_mm > 0.0) || !(options.corridor_mm >= 0.0)) {
      throw Error("--resolution-mm must be positive and --corridor-mm at least 0");
    }
    // The map's bytes are read once: parsed from them and hashed, so the bundle's digest
    // describes exactly what was built.
    const std::string bytes = yamlio::read_file(options.map_path);
    const map::Map m = map::load_map_string(bytes, options.map_path);
    map::BuildOptions build;
    build.parameters.decomposition = options.method;
    build.parameters.max_overshoot_mm = options.max_overshoot_mm;
    map::Bundle bundle = map::build_bundle(m, options.map_path, bytes, build);
    std::ostringstream planning_summary;
    add_planning(bundle, options.resolution_mm, options.corridor_mm, planning_summary, err);
    map::write_bundle(bundle, options.output_dir);

    std::size_t pieces = 0;
    for (const auto& o : bundle.obstacles) pieces += o.border ? 0 : o.pieces.size();
    out << "built " << options.output_dir << " from " << options.map_path << " (map '" << m.name
        << "')\n";
    out << "obstacles: " << m.obstacles.size() << " -> " << pieces << " convex pieces ("
        << options.method << "), plus 4 table borders\n";
    for (const auto& s : bundle.shapes) {
      std::size_t elements = 0, vertices = 0;
      for (const auto& p : s.pieces) {
        elements += p.expanded.elements.size();
        vertices += p.expanded.circumscribed.size();
      }
      out << "shape " << s.shape << ": radius " << fixed(s.radius_mm, 2) << " mm, "
          << s.pieces.size() << " expanded pieces, " << elements << " boundary elements, "
          << vertices << " circumscribed vertices (overshoot <= " << num(options.max_overshoot_mm)
          << " mm)\n";
    }
    out << planning_summary.str();
    return code(ExitCode::ok);
  });
}

int run_check(const CheckOptions& options, std::ostream& out, std::ostream& err) {
  return guarded("nav-map", err, [&] {
    const map::Map m = map::load_map_file(options.map_path);
    print_summary(m, options.map_path, out);
    return code(ExitCode::ok);
  });
}

int nav_map_main(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  CLI::App app{
      "nav-map: validate a tablenav-map/1 table map and precompute what the robot needs.\n"
      "Units: mm, mm/s, mm/s^2, s; map angles in degrees (keys ending in _deg).\n"
      "Exit codes: 0 done, 1 failed, 2 bad input or usage.",
      "nav-map"};
  app.require_subcommand(1, 1);

  CheckOptions check;
  CLI::App* check_cmd = app.add_subcommand(
      "check",
      "Validate MAP and print a summary: obstacles, vertices, reflex vertices, each robot "
      "shape's circumcircle radius about the fulcrum (the obstacle expansion radius), goals. "
      "Problems are reported as FILE:LINE:COL: error: ... with exit code 2.");
  check_cmd->add_option("MAP", check.map_path, "map file (YAML, format tablenav-map/1)")
      ->required();

  const CLI::Validator kPositive(
      [](std::string& text) {
        double v = 0.0;
        const bool ok = CLI::detail::lexical_cast(text, v) && std::isfinite(v) && v > 0.0;
        return ok ? std::string() : "must be a positive number, got " + text;
      },
      "POSITIVE");
  const CLI::IsMember kMethods({"keil-snoeyink", "cgal-optimal", "hertel-mehlhorn"});
  DecomposeOptions decompose;
  CLI::App* decompose_cmd = app.add_subcommand(
      "decompose", "Split every obstacle of MAP into convex pieces and print them.");
  decompose_cmd->add_option("MAP", decompose.map_path, "map file (YAML, format tablenav-map/1)")
      ->required();
  decompose_cmd->add_option("--decomposition", decompose.method, kDecompositionHelp)
      ->capture_default_str()
      ->check(kMethods);
  decompose_cmd->add_flag("--json", decompose.json,
                          "print one JSON document: {\"obstacles\":[{\"name\":..., "
                          "\"pieces\":[[[x_mm,y_mm],...],...]}]}");

  BuildOptions build;
  CLI::App* build_cmd = app.add_subcommand(
      "build",
      "Precompute the artefact bundle of MAP into DIR: convex pieces, the four table borders, "
      "and for every robot shape the obstacles expanded by its circumcircle radius (exact "
      "arcs), their circumscribed polygons and bounding boxes. Written atomically: a failed "
      "build leaves a previous bundle in DIR intact.");
  build_cmd->add_option("MAP", build.map_path, "map file (YAML, format tablenav-map/1)")
      ->required();
  build_cmd->add_option("-o,--output", build.output_dir, "bundle directory to write")->required();
  build_cmd->add_option("--decomposition", build.method, kDecompositionHelp)
      ->capture_default_str()
      ->check(kMethods);
  build_cmd
      ->add_option("--max-overshoot-mm", build.max_overshoot_mm,
                   "largest distance, in mm, by which a circumscribed polygon may stand "
                   "out of the exact expanded shape")
      ->capture_default_str()
      ->check(kPositive);

  build_cmd
      ->add_option("--resolution-mm", build.resolution_mm,
                   "cell size, in mm, of the navigation-function grids (one per goal and robot "
                   "shape; a 3000 x 2000 mm table at 10 mm is 300 x 200 cells)")
      ->capture_default_str()
      ->check(kPositive);
  build_cmd
      ->add_option("--corridor-mm", build.corridor_mm,
                   "width, in mm, of the corridor round the tangent-graph paths to each goal "
                   "(from every other goal) outside which its NF is left +inf; 0 = whole table")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);

  PathOptions path;
  CLI::App* path_cmd = app.add_subcommand(
      "path",
      "Shortest path for a robot shape on the tangent graph of BUNDLE, from --from to --to. A "
      "start or goal where the outline fits at no heading (the start's shrunk by "
      "--safety-margin-mm, the goal's grown by it) is refused, naming the obstacle (exit 2). A "
      "start "
      "(goal) inside the circumcircle clearance where the outline fits is left (entered) by its "
      "nearest boundary point: the goal then needs docking. Exit code 1 when there is no path.");
  path_cmd->add_option("BUNDLE", path.bundle_dir, "bundle directory (nav-map build -o)")
      ->required();
  path_cmd->add_option("--from", path.from, "start X,Y in mm (world frame)")->required();
  path_cmd->add_option("--to", path.to, "goal X,Y in mm (world frame)")->required();
  path_cmd->add_option("--shape", path.shape, "robot shape name")->capture_default_str();
  path_cmd
      ->add_option("--safety-margin-mm", path.safety_margin_mm,
                   "the goal's outline is checked grown by this (nav-run's safety_margin_mm), "
                   "the start's shrunk by it")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  path_cmd->add_flag("--json", path.json,
                     "print one JSON document: {\"length_mm\":L, \"status\":\"found\"|\"no_path\", "
                     "\"waypoints\":[[x_mm,y_mm],...]}");

  ExportRosOptions ros;
  CLI::App* ros_cmd = app.add_subcommand(
      "export-ros",
      "Write ROS map_server PGM + YAML pairs into DIR: occupancy.{pgm,yaml} (the obstacles, "
      "not expanded) and nf-GOAL-SHAPE.{pgm,yaml} (the goal's navigation function, white at the "
      "goal, black where unreachable, mode: scale), at the NF's resolution, for RViz and "
      "other tools.");
  ros_cmd->add_option("BUNDLE", ros.bundle_dir, "bundle directory (nav-map build -o)")->required();
  ros_cmd->add_option("--goal", ros.goal, "goal name (from the map's goals)")->required();
  ros_cmd->add_option("--shape", ros.shape, "robot shape name")->capture_default_str();
  ros_cmd->add_option("-o,--output", ros.output_dir, "directory to write the files into")
      ->required();

  if (const auto rc = parse_command_line(app, argc, argv, out, err)) return *rc;
  if (check_cmd->parsed()) return run_check(check, out, err);
  if (decompose_cmd->parsed()) return run_decompose(decompose, out, err);
  if (build_cmd->parsed()) return run_build(build, out, err);
  if (path_cmd->parsed()) return run_path(path, out, err);
  if (ros_cmd->parsed()) return run_export_ros(ros, out, err);
  return code(ExitCode::bad_input);
}

}  // namespace nav::cli
