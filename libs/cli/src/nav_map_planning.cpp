// nav-map path and export-ros, and the planning step of nav-map build.

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <ostream>
#include <sstream>

#include "nav/cli/nav_map.hpp"
#include "nav/collision/world.hpp"
#include "nav/core/atomic_file.hpp"
#include "nav/core/error.hpp"
#include "nav/geometry/parse.hpp"
#include "nav/map/bundle.hpp"
#include "nav/planning/planning.hpp"
#include "nav/run/feasibility.hpp"
#include "nav_map_planning.hpp"
#include "tool.hpp"

namespace nav::cli {
namespace {

std::string mm(double v) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << v;
  return s.str();
}

// Rows top (largest y) first, as image viewers and map_server expect.
void write_pgm(const std::filesystem::path& path, int width, int height,
               const std::vector<std::uint8_t>& bottom_up) {
  std::string bytes =
      "P5\n# tablenav\n" + std::to_string(width) + " " + std::to_string(height) + "\n255\n";
  for (int iy = height - 1; iy >= 0; --iy) {
    bytes.append(
        reinterpret_cast<const char*>(bottom_up.data()) + static_cast<std::ptrdiff_t>(iy) * width,
        static_cast<std::size_t>(width));
  }
  write_file_atomic(path.string(), bytes);
}

void write_map_yaml(const std::filesystem::path& path, const std::string& image,
                    const map::NavGrid& g, const char* mode, double occupied, double free) {
  std::ostringstream out;
  out << "image: " << image << "\n"
      << "mode: " << mode << "\n"
      << "resolution: " << g.resolution_mm / 1000.0 << "\n"
      << "origin: [" << g.origin_mm.x / 1000.0 << ", " << g.origin_mm.y / 1000.0 << ", 0.0]\n"
      << "negate: 0\n"
      << "occupied_thresh: " << occupied << "\n"
      << "free_thresh: " << free << "\n";
  write_file_atomic(path.string(), out.str());
}

}  // namespace

ProgressBar::ProgressBar(std::ostream& err, std::string label)
    : err_(err), label_(std::move(label)), start_(std::chrono::steady_clock::now()) {
  enabled_ = &err == &std::cerr && ::isatty(STDERR_FILENO) != 0;
}

ProgressBar::~ProgressBar() {
  if (shown_) err_ << "\n";
}

void ProgressBar::operator()(double fraction) {
  if (!enabled_) return;
  const auto elapsed = std::chrono::steady_clock::now() - start_;
  if (elapsed < std::chrono::seconds(1)) return;
  const int percent = static_cast<int>(std::clamp(fraction, 0.0, 1.0) * 100.0);
  if (shown_ && percent == last_percent_) return;
  constexpr int kWidth = 30;
  const int filled = percent * kWidth / 100;
  err_ << "\r" << label_ << " [" << std::string(static_cast<std::size_t>(filled), '#')
       << std::string(static_cast<std::size_t>(kWidth - filled), '.') << "] " << std::setw(3)
       << percent << "%" << std::flush;
  shown_ = true;
  last_percent_ = percent;
}

void add_planning(map::Bundle& bundle, double resolution_mm, double corridor_mm, std::ostream& out,
                  std::ostream& err) {
  planning::PlanningBuildOptions options;
  options.resolution_mm = resolution_mm;
  options.corridor_mm = corridor_mm;
  {
    ProgressBar bar(err, "nav-map build: NF grids");
    options.progress = [&bar](double f) { bar(f); };
    planning::add_planning_artefacts(bundle, options);
  }
  for (const map::GraphData& g : bundle.graphs) {
    out << "shape " << g.shape << ": tangent graph " << g.nodes.size() << " nodes, "
        << g.edges.size() << " edges\n";
  }
  if (!bundle.nav_grids.empty()) {
    const map::NavGrid& g = bundle.nav_grids.front();
    out << "NF grids: " << bundle.nav_grids.size() << " (goals x shapes), " << g.width << " x "
        << g.height << " cells of " << g.resolution_mm << " mm";
    if (corridor_mm > 0) out << ", corridor " << corridor_mm << " mm";
    out << "\n";
  }
}

int run_path(const PathOptions& options, std::ostream& out, std::ostream& err) {
  return guarded("nav-map", err, [&] {
    const geometry::Vec2 from = geometry::parse_point(options.from, "--from");
    const geometry::Vec2 to = geometry::parse_point(options.to, "--to");
    const map::Bundle bundle = map::read_bundle(options.bundle_dir);
    const map::ShapeGeometry* shape = bundle.find_shape(options.shape);
    if (shape == nullptr) {
      std::string known;
      for (const auto& s : bundle.shapes) known += (known.empty() ? "" : ", ") + s.shape;
      throw Error("the bundle has no robot shape '" + options.shape + "' (it has " + known + ")");
    }
    // A start or goal the outline cannot occupy at any heading is refused before planning (a
    // path "entering it last" would lead nowhere), as nav-run refuses them: the start with the
    // outline shrunk by the margin (less is a placement error the robot backs out of), the goal
    // grown by it (the controller's outline).
    const collision::CollisionWorld shrunk =
        run::make_shrunk_world(bundle, options.shape, options.safety_margin_mm);
    const run::Feasibility start_check(bundle, shrunk);
    const run::HeadingFit start_fit = start_check.any_heading(from, 0.0, 0.0);
    if (!start_fit.fits_somewhere) {
      throw Error(
          "start " + run::describe_point(from) + ": " +
          run::describe_misfit(start_check, start_fit.blocked, -options.safety_margin_mm, true));
    }
    run::RunParams params;  // nav-run's goal and heading tolerances
    params.safety_margin_mm = options.safety_margin_mm;
    const double bearing = std::atan2(to.y - from.y, to.x - from.x);
    const std::optional<double> goal_heading = run::check_goal_feasibility(
        bundle, options.shape, {to.x, to.y, 0.0}, false, bearing, params, "goal");
    const planning::TangentGraph graph = planning::load_tangent_graph(bundle, options.shape);
    planning::PathPlanner planner(graph, shape->radius_mm);
    const planning::PathResult r = planner.plan(from, to);
    if (options.json) {
      nlohmann::json waypoints = nlohmann::json::array();
      for (const geometry::Vec2 w : r.waypoints) waypoints.push_back({w.x, w.y});
      nlohmann::json doc = {{"status", planning::to_string(r.status)}, {"waypoints", waypoints}};
      doc["length_mm"] = r ? nlohmann::json(r.length_mm) : nlohmann::json(nullptr);
      out << doc.dump() << "\n";
    } else if (r) {
      out << "path (" << options.shape << "): " << mm(r.length_mm) << " mm, " << r.waypoints.size()
          << " waypoints\n";
      // The outline fits there (checked above); only the circumcircle does not.
      if (r.start_moved) {
        out << "  the start lies inside the circumcircle clearance: leaving it first\n";
      }
      if (r.goal_moved) {
        out << "  the goal lies inside the circumcircle clearance: docking needed\n";
      }
      if (goal_heading) {
        out << "  the outline fits at the goal only at some headings: nav-run ends at "
            << mm(*goal_heading * 180.0 / std::numbers::pi)
            << " deg there (the nearest to the bearing from the start, "
            << mm(bearing * 180.0 / std::numbers::pi) << " deg)\n";
      }
      for (const geometry::Vec2 w : r.waypoints) out << "  " << mm(w.x) << ", " << mm(w.y) << "\n";
    } else {
      out << "no path (" << planning::to_string(r.status) << ")\n";
    }
    return r ? code(ExitCode::ok) : code(ExitCode::failed);
  });
}

int run_export_ros(const ExportRosOptions& options, std::ostream& out, std::ostream& err) {
  return guarded("nav-map", err, [&] {
    const map::Bundle bundle = map::read_bundle(options.bundle_dir);
    const map::NavGrid* grid = bundle.find_nav_grid(options.goal, options.shape);
    if (grid == nullptr) {
      std::string known;
      for (const auto& g : bundle.nav_grids) {
        known += (known.empty() ? "" : ", ") + g.goal + "/" + g.shape;
      }
      throw Error("the bundle has no NF grid for goal '" + options.goal + "' and shape '" +
                  options.shape + "' (it has " + (known.empty() ? "none" : known) + ")");
    }
    namespace fs = std::filesystem;
    const fs::path dir(options.output_dir);
    fs::create_directories(dir);

    // Occupancy: the obstacles themselves (not expanded), at the NF's cells.
    const auto mask =
        planning::make_free_mask(bundle.map.table.width_mm, bundle.map.table.height_mm,
                                 planning::obstacle_pieces(bundle), 0.0, grid->resolution_mm);
    std::vector<std::uint8_t> occupancy(mask.free.size());
    for (std::size_t i = 0; i < occupancy.size(); ++i) occupancy[i] = mask.free[i] ? 254 : 0;
    write_pgm(dir / "occupancy.pgm", mask.width, mask.height, occupancy);
    write_map_yaml(dir / "occupancy.yaml", "occupancy.pgm", *grid, "trinary", 0.65, 0.196);

    // NF: white at the goal, darker farther away, black where unreachable ("scale" mode).
    float highest = 0.0f;
    for (float v : grid->values) {
      if (std::isfinite(v)) highest = std::max(highest, v);
    }
    std::vector<std::uint8_t> nf(grid->values.size());
    for (std::size_t i = 0; i < nf.size(); ++i) {
      const float v = grid->values[i];
      nf[i] =
          !std::isfinite(v)
              ? 0
              : static_cast<std::uint8_t>(254 - std::lround(253.0 * v / std::max(highest, 1.0f)));
    }
    // Named like the bundle's .npy: characters other than letters, digits, '-', '_' become '_'.
    const auto token = [](std::string name) {
      for (char& c : name) {
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
      }
      return name;
    };
    const std::string stem = "nf-" + token(options.goal) + "-" + token(options.shape);
    write_pgm(dir / (stem + ".pgm"), grid->width, grid->height, nf);
    write_map_yaml(dir / (stem + ".yaml"), stem + ".pgm", *grid, "scale", 0.999, 0.001);
    out << "wrote " << (dir / "occupancy.yaml").string() << " and "
        << (dir / (stem + ".yaml")).string() << " (" << grid->width << " x " << grid->height
        << " cells of " << grid->resolution_mm << " mm; NF up to " << mm(highest) << " mm)\n";
    return code(ExitCode::ok);
  });
}

}  // namespace nav::cli
