#pragma once
// Everything tunable in a run, with the defaults docs/tuning.md documents; loadable from a
// parameters YAML file (every key optional; unknown keys are errors).

#include <string>

#include "nav/collision/world.hpp"
#include "nav/dwa/controller.hpp"
#include "nav/dwa/docking.hpp"
#include "nav/estimate/pose_filter.hpp"
#include "nav/estimate/tracker.hpp"
#include "nav/planning/path_planner.hpp"
#include "nav/sensing/sim_sensors.hpp"
#include "nav/sim/robot_model.hpp"

namespace nav::run {

struct RunParams {
  dwa::ControllerParams controller;
  double goal_tolerance_mm = 20.0;
  double heading_tolerance_rad = 3.0 * 3.14159265358979323846 / 180.0;
  /// Docking (docs/docking.md): a goal where the robot cannot turn on the spot is reached along a
  /// straight approach, slowly, with the outline grown by this margin instead of the safety
  /// margin (the approach is slow and straight: what the safety margin covers hardly arises).
  double dock_margin_mm = dwa::kDefaultDockMargin_mm;
  double dock_speed_mm_s = 150.0;
  /// The controller checks motions with the robot outline grown by this much (mm): the margin
  /// for what the arc model leaves out (acceleration within a cycle, latency, slip).
  double safety_margin_mm = collision::kDefaultSafetyMargin_mm;
  /// The margin follows the pose estimate's uncertainty: the outline is grown by
  /// min(max(safety_margin_mm, margin_sigma_k × σ), max_safety_margin_mm), σ the 1-σ radius of
  /// the position estimate (docs/tuning.md). The bound keeps the Eurobot passages open.
  double margin_sigma_k = 2.0;
  double max_safety_margin_mm = 30.0;
  /// The pose filter's and the tracker's parameters (a --sensors file sets them; its
  /// wheel_base_mm is the robot's).
  estimate::PoseFilterParams pose_filter;
  estimate::TrackerParams tracker;
  /// dwa: aim at the next waypoint this close to the current (planning::next_waypoint).
  double waypoint_switch_mm = planning::kDefaultWaypointSwitch_mm;
  double replan_period_s = 0.5;
  /// The drives act on a setpoint this long after it is sent (s): the controller plans from the
  /// pose predicted over the commands in flight. Set it to the measured latency of the robot.
  double latency_compensation_s = 0.0;
  /// gdwa-rhc: within this distance of the goal the DWA ranking takes over (mm).
  double final_approach_mm = 300.0;
  double time_limit_s = 60.0;  ///< per leg of a mission
  /// false: no tangent-graph path; dwa aims straight at the goal (shows the local-minimum
  /// failure of a purely local planner; gdwa-rhc still follows its NF).
  bool global_planning = true;
  /// The simulated robot (--bus sim): its true limits come from the map; these are its flaws.
  double sim_latency_s = 0.0;
  double sim_ticks_per_mm = 0.0;
  double sim_slip_stddev = 0.0;
  /// Where the simulated robot truly starts relative to the --start pose it is told (mm, rad).
  geometry::Pose sim_start_error{0.0, 0.0, 0.0};
  /// The simulated sensors (sim.localisation, sim.detector): off unless the file names them.
  sensing::SimSensorsConfig sim_sensors;
  std::uint64_t seed = 1;
};

/// Reads a parameters file over `defaults`. Throws nav::Error (FILE:LINE:COL) on bad input.
RunParams load_params_file(const std::string& path, const RunParams& defaults = {});

}  // namespace nav::run
