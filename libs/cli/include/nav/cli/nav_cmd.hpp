#pragma once
// nav-cmd: a small command-line client of nav-run's navigation service (docs/service.md).

#include <csignal>
#include <iosfwd>

namespace nav::cli {

/// Parses `nav-cmd` arguments, sends the command and prints the service's replies and events
/// (JSON lines). Exit codes: 0 done (goto: reached), 1 the goal failed or the command was
/// rejected, 2 bad usage or no service there. `interrupt` (may be null) ends `watch`.
int nav_cmd_main(int argc, const char* const* argv, std::ostream& out, std::ostream& err,
                 const volatile std::sig_atomic_t* interrupt = nullptr);

}  // namespace nav::cli
