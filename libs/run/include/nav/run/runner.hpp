#pragma once
// The run loop of nav-run: every control period it polls the drives, lets the supervisor decide
// what may be sent, integrates odometry, plans (tangent graph) and follows the path (DWA ranking)
// or descends the navigation function (GDWA/RHC), and logs. The same loop drives the simulated
// robot (--bus sim, simulated time) and the real one over CAN (wall-clock time).

#include <csignal>
#include <iosfwd>
#include <limits>
#include <string>

#include "nav/can/supervisor.hpp"
#include "nav/can/wheel_drives.hpp"
#include "nav/map/bundle.hpp"
#include "nav/run/mission.hpp"
#include "nav/run/params.hpp"
#include "nav/sim/robot_model.hpp"

namespace nav::run {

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
  int exit_code() const { return outcome == RunOutcome::reached ? 0 : 1; }
};

/// Time for the loop: simulated (advance the model one period) or real (sleep until the next).
class CycleClock {
 public:
  virtual ~CycleClock() = default;
  virtual can::MonoTime now() = 0;
  virtual void next_cycle(double cycle_s) = 0;
};

struct RunSetup {
  const map::Bundle* bundle = nullptr;
  Mission mission;
  geometry::Pose start;
  RunParams params;
  const OpponentScript* opponent = nullptr;
  can::WheelDrives* drives = nullptr;
  CycleClock* clock = nullptr;
  const sim::RobotModel* truth = nullptr;  ///< simulation: true pose for the log and clearance
  std::ostream* log = nullptr;             ///< trajectory CSV (docs/cli.md contract)
  can::SupervisorLimits supervisor;
  const volatile std::sig_atomic_t* interrupt = nullptr;  ///< set by a signal handler
};

/// Runs the mission. Throws nav::Error only during set-up (unknown shape, bad bundle); the loop
/// itself reports through the RunReport.
RunReport run_mission(const RunSetup& setup);

/// The header line of the trajectory log.
const char* log_header();

}  // namespace nav::run
