#pragma once
// nav-sim: the other end of nav-run's CAN bus for tests and bench work. Two simulated drives
// (ODrive CAN Simple, CiA 402 or mapped, per the drive configuration) answer on a real bus
// (cannelloni UDP, or SLCAN on a tty / a pseudo-terminal it creates), with the robot model behind
// them in real time; it can log the true pose in nav-run's trajectory CSV format.

#include <csignal>
#include <iosfwd>
#include <string>
#include <vector>

#include "nav/cli/exit_code.hpp"

namespace nav::cli {

/// nav-sim's options, as on the command line (nav-sim --help says what each means).
struct NavSimOptions {
  std::string map;       ///< bundle directory or map YAML (the robot's size and limits)
  std::string bus;       ///< udp:HOST:PORT[:LOCALPORT], slcan:TTY or slcan:pty
  std::string drives;    ///< drive configuration YAML; empty: the built-in one
  std::string start;     ///< "X,Y,DEG" (nav/geometry/parse.hpp) or a goal name
  std::string log;       ///< true-pose CSV in nav-run's trajectory columns, written atomically
  std::string pty_link;  ///< with slcan:pty: a symlink to the pty
  std::string cia402_reaction = "quick-stop";  ///< or disable-voltage, fault
  double latency_s = 0.0, ticks_per_mm = 0.0, slip = 0.0, drop_rate = 0.0;
  double duration_s = 0.0;  ///< 0: until interrupted
  double watchdog_s = 0.1, log_period_s = 0.01, step_s = 0.001;
  long long seed = 1;
  /// The simulated sensors (docs/sensing.md): a parameters file whose sim.localisation and
  /// sim.detector play them, the sensors file saying where nav-run listens, and the scripted
  /// opponents the detector sees (and nav-sim logs).
  std::string params;
  std::string sensors;
  std::vector<std::string> opponents;
};

/// Runs nav-sim with parsed options until `interrupt` (may be null) is set or duration_s
/// passes: 0 stopped as asked, 2 bad input or an error.
int run_nav_sim(const NavSimOptions& options, std::ostream& out, std::ostream& err,
                const volatile std::sig_atomic_t* interrupt = nullptr);

/// Parses `nav-sim` arguments and runs until `interrupt` (may be null) is set or --duration-s
/// passes. Exit codes: 0 stopped as asked, 2 bad input or usage.
int nav_sim_main(int argc, const char* const* argv, std::ostream& out, std::ostream& err,
                 const volatile std::sig_atomic_t* interrupt = nullptr);

}  // namespace nav::cli
