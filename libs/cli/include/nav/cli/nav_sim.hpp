#pragma once
// nav-sim: the other end of nav-run's CAN bus for tests and bench work. Two simulated drives
// (ODrive CAN Simple, CiA 402 or mapped, per the drive configuration) answer on a real bus
// (cannelloni UDP, or SLCAN on a tty / a pseudo-terminal it creates), with the robot model behind
// them in real time; it can log the true pose in nav-run's trajectory CSV format.

#include <csignal>
#include <iosfwd>

namespace nav::cli {

/// Parses `nav-sim` arguments and runs until `interrupt` (may be null) is set or --duration-s
/// passes. Exit codes: 0 stopped as asked, 2 bad input or usage.
int nav_sim_main(int argc, const char* const* argv, std::ostream& out, std::ostream& err,
                 const volatile std::sig_atomic_t* interrupt = nullptr);

}  // namespace nav::cli
