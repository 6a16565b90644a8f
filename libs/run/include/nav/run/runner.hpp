#pragma once
// The run loop of nav-run: every control period it polls the drives, lets the supervisor decide
// what may be sent (drive::DriveSession), folds the wheel travel and the sensors' pose
// measurements into the pose filter, tracks the other robots, places the opponents, lets the
// leg follower choose the command (LegFollower: tangent-graph path with the DWA ranking or NF
// descent with GDWA/RHC, final heading), sends it and logs the cycle (trajectory::Writer). The
// same loop drives the simulated robot (--bus sim, simulated time) and the real one over CAN
// (wall-clock time); the parts it calls each have their own header and tests.

#include <csignal>
#include <iosfwd>
#include <limits>
#include <span>
#include <string>

#include "nav/drive/supervisor.hpp"
#include "nav/drive/wheel_drives.hpp"
#include "nav/estimate/pose_filter.hpp"
#include "nav/map/bundle.hpp"
#include "nav/run/cycle_clock.hpp"
#include "nav/run/mission.hpp"
#include "nav/run/params.hpp"
#include "nav/run/sensor_feed.hpp"
#include "nav/run/service_link.hpp"
#include "nav/sim/truth.hpp"

namespace nav::run {

class ShapeSet;
class MatchSignals;

/// Moves the simulated robot when the service sets the pose before a match (set_pose).
class RobotPlacer {
 public:
  virtual ~RobotPlacer() = default;
  virtual void place(const geometry::Pose& pose) = 0;
};

enum class RunOutcome : int {
  reached = 0,      ///< every leg's goal reached (and its heading)
  timed_out = 1,    ///< a leg took longer than its time limit
  no_path = 2,      ///< a goal cannot be reached from where the robot is
  collision = 3,    ///< the true robot touched an obstacle (simulation only)
  drive_fault = 4,  ///< the supervisor stopped the robot (stale feedback, fault, bus-off)
  interrupted = 5,  ///< SIGINT / SIGTERM
};
const char* to_string(RunOutcome outcome);

struct RunReport {
  RunOutcome outcome = RunOutcome::reached;
  std::string message;          ///< one line: what happened
  double time_s = 0.0;          ///< from the first cycle to the end
  double path_length_mm = 0.0;  ///< travelled (true pose in simulation, estimate otherwise)
  double shortest_mm = 0.0;     ///< sum of each leg's first tangent-graph path length
  double min_clearance_mm = std::numeric_limits<double>::quiet_NaN();  ///< simulation only
  int cycles = 0;
  double worst_cycle_ms = 0.0;  ///< longest computation of one cycle (thread CPU time)
  int legs_reached = 0;
  int goals_failed = 0;  ///< service: goals that ended without being reached
  int contacts = 0;      ///< service in simulation: times the true robot touched something
  /// The pose filter's measurement counts (accepted, gated out, too old) and replays.
  estimate::PoseFilterCounters localisation;
  double max_sigma_mm = 0.0;  ///< largest 1-σ position radius of the estimate
  std::uint64_t tracks_started = 0;
  int exit_code() const { return outcome == RunOutcome::reached ? 0 : 1; }
};

struct RunSetup {
  const map::Bundle* bundle = nullptr;
  Mission mission;
  geometry::Pose start;
  RunParams params;
  /// Scripted opponents (simulation): the true robots on the table; at most
  /// OpponentDiscs::kCapacity.
  std::span<const OpponentScript> opponents;
  /// Where the pose measurements and the other robots' detections come from (null: none; the
  /// estimate is then dead reckoning, and scripted opponents are seen as they truly are).
  SensorFeed* sensors = nullptr;
  /// The other robots come from the feed's detections (tracked), not from the scripts.
  bool opponents_from_sensors = false;
  /// The feed carries a localisation: the safety margin follows the estimate's σ
  /// (RunParams::margin_sigma_k). Without one the margin stays at its base: dead reckoning's σ
  /// (mostly the start heading's 1° over the metres driven) would widen it to the bound within
  /// a table crossing and close the passages the base margin was chosen for.
  bool margin_follows_sigma = false;
  drive::WheelDrives* drives = nullptr;
  CycleClock* clock = nullptr;
  const sim::GroundTruth* truth = nullptr;  ///< simulation: true pose for the log and clearance
  std::ostream* log = nullptr;              ///< trajectory CSV (docs/trajectory-log.md)
  drive::SupervisorLimits supervisor;
  const volatile std::sig_atomic_t* interrupt = nullptr;  ///< set by a signal handler

  /// The navigation service (nav-run --serve, docs/service.md): goals come from it, `mission`
  /// stays empty, and the loop runs until interrupted, holding still between goals.
  ServiceLink* service = nullptr;
  /// Service: every shape's runtime, shared with the service thread (which prepares legs).
  ShapeSet* shapes = nullptr;
  std::string initial_shape = "default";  ///< service: the shape the robot starts with
  /// Service: > 0, the match lasts this long from the start signal (docs/service.md).
  double match_s = 0.0;
  RobotPlacer* placer = nullptr;  ///< simulation: set_pose moves the simulated robot too
  /// Service: the start and emergency-stop inputs on the bus (null: none), read each cycle.
  MatchSignals* signals = nullptr;
};

/// Runs the mission. Throws nav::Error only during set-up (unknown shape, bad bundle); the loop
/// itself reports through the RunReport.
RunReport run_mission(const RunSetup& setup);

}  // namespace nav::run
