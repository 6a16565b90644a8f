#pragma once
// nav-run: loads a bundle and drives the robot to a goal (or through a mission); --bus sim runs
// the built-in simulated robot in simulated time.

#include <csignal>
#include <iosfwd>

namespace nav::cli {

/// Parses `nav-run` arguments and runs. `interrupt` (may be null) is polled every cycle: a
/// signal handler sets it to stop the robot safely.
int nav_run_main(int argc, const char* const* argv, std::ostream& out, std::ostream& err,
                 const volatile std::sig_atomic_t* interrupt = nullptr);

}  // namespace nav::cli
