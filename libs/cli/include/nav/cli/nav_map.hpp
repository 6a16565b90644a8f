#pragma once
// nav-map: the offline tool. The app's main() only forwards to nav_map_main; tests call the same
// functions with argument arrays and string streams.

#include <iosfwd>
#include <string>

#include "nav/cli/exit_code.hpp"

namespace nav::cli {

struct CheckOptions {
  std::string map_path;
};

/// `nav-map check`: validates the map and prints a summary to `out`; errors go to `err`.
int run_check(const CheckOptions& options, std::ostream& out, std::ostream& err);

struct DecomposeOptions {
  std::string map_path;
  std::string method = "keil-snoeyink";
  bool json = false;
};

/// `nav-map decompose`: the convex pieces of every obstacle, as text or one JSON document.
int run_decompose(const DecomposeOptions& options, std::ostream& out, std::ostream& err);

struct BuildOptions {
  std::string map_path;
  std::string output_dir;
  std::string method = "keil-snoeyink";
  double max_overshoot_mm = 1.0;
  double resolution_mm = 10.0;  ///< NF grid cell size
  double corridor_mm = 0.0;     ///< NF corridor width round tangent-graph paths; 0: whole table
};

/// `nav-map build`: writes the artefact bundle atomically and prints what it holds.
int run_build(const BuildOptions& options, std::ostream& out, std::ostream& err);

struct PathOptions {
  std::string bundle_dir;
  std::string from;  ///< "X,Y" in mm (nav/geometry/parse.hpp)
  std::string to;    ///< "X,Y" in mm
  std::string shape = "default";
  /// The goal is checked with the outline grown by this (nav-run's safety margin), the start
  /// with it shrunk by this (nav/run/feasibility.hpp).
  double safety_margin_mm = 10.0;
  bool json = false;
};

/// `nav-map path`: the tangent-graph shortest path; exit 1 (and status no_path) when there is
/// none. JSON: {"length_mm":L,"status":"found","waypoints":[[x,y],...]}. A start or goal where
/// the shape's outline fits at no heading is bad input (nav::Error, exit 2), named before any
/// path is planned.
int run_path(const PathOptions& options, std::ostream& out, std::ostream& err);

struct ExportRosOptions {
  std::string bundle_dir;
  std::string goal;
  std::string shape = "default";
  std::string output_dir;
};

/// `nav-map export-ros`: ROS map_server PGM + YAML pairs of the occupancy and of the goal's NF.
int run_export_ros(const ExportRosOptions& options, std::ostream& out, std::ostream& err);

/// Parses `nav-map` arguments (argv[0] is the program name) and runs the subcommand.
int nav_map_main(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace nav::cli
