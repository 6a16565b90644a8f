#pragma once
// nav-run: loads a bundle and drives the robot to a goal (or through a mission); --bus sim runs
// the built-in simulated robot in simulated time.

#include <csignal>
#include <iosfwd>
#include <string>
#include <vector>

#include "nav/cli/exit_code.hpp"

namespace nav::cli {

/// nav-run's options, as on the command line (nav-run --help says what each means).
struct NavRunOptions {
  std::string bundle;                  ///< bundle directory (nav-map build -o)
  std::string start;                   ///< "X,Y,DEG" (nav/geometry/parse.hpp)
  std::string goal;                    ///< a goal name, "X,Y" or "X,Y,DEG"; or give mission
  std::string mission;                 ///< mission YAML
  std::string bus = "sim";             ///< sim, socketcan:, slcan:, udp:, log: (docs/can.md)
  std::string drives;                  ///< drive configuration YAML; empty: the built-in one
  std::string can_log;                 ///< record every frame, candump -L
  std::string ranking, sampling;       ///< empty: the parameters' own
  std::string log;                     ///< trajectory CSV (docs/cli.md), written atomically
  std::string params;                  ///< parameters YAML (docs/tuning.md)
  std::vector<std::string> opponents;  ///< scripted opponent YAMLs (simulation; up to four)
  std::string sensors;                 ///< live sensors YAML tablenav-sensors/1 (docs/sensing.md)
  std::string shape = "default";       ///< robot shape for a single goal
  long long seed = -1;                 ///< < 0: the parameters' seed
  bool no_reverse = false, no_global = false;
  double time_limit_s = 0.0;        ///< per goal; 0: the parameters' own
  std::string serve;                ///< the service's endpoint (docs/service.md); empty: no service
  double match_s = 0.0;             ///< service: > 0, the match rules with this match length
  double strategy_timeout_s = 0.0;  ///< service: > 0, a silent strategy counts as lost
  std::string on_strategy_loss = "stop";  ///< service: stop | finish
  std::string side = "A";                 ///< A, or B: mirrored across the map's symmetry
  std::string start_frame, estop_frame;   ///< service: CAN inputs, ID#DATA (cansend syntax)
  double sim_speed = -1.0;  ///< --bus sim: times real time; 0: as fast as possible; < 0: default
};

/// Runs nav-run with parsed options: 0 goal reached, 1 the run failed, 2 bad input (before the
/// robot is touched) or an error during the run, after which the drives are commanded to zero.
int run_nav_run(const NavRunOptions& options, std::ostream& out, std::ostream& err,
                const volatile std::sig_atomic_t* interrupt = nullptr);

/// Parses `nav-run` arguments and runs. `interrupt` (may be null) is polled every cycle: a
/// signal handler sets it to stop the robot safely.
int nav_run_main(int argc, const char* const* argv, std::ostream& out, std::ostream& err,
                 const volatile std::sig_atomic_t* interrupt = nullptr);

}  // namespace nav::cli
