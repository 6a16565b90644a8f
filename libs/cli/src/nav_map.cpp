#include "nav/cli/nav_map.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <iomanip>
#include <numbers>
#include <ostream>

#include "nav/core/error.hpp"
#include "nav/map/load.hpp"

namespace nav::cli {
namespace {

constexpr int code(ExitCode c) { return static_cast<int>(c); }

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
}

}  // namespace

int run_check(const CheckOptions& options, std::ostream& out, std::ostream& err) {
  try {
    const map::Map m = map::load_map_file(options.map_path);
    print_summary(m, options.map_path, out);
    return code(ExitCode::ok);
  } catch (const Error& e) {
    err << e.what() << "\n";
    return code(ExitCode::bad_input);
  }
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

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e, out, err);
    return rc == 0 ? code(ExitCode::ok) : code(ExitCode::bad_input);
  }
  if (check_cmd->parsed()) return run_check(check, out, err);
  return code(ExitCode::bad_input);
}

}  // namespace nav::cli
