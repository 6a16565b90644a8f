#pragma once
// Private to nav::cli: the tool boundary every command line shares. Exceptions stop here and
// nowhere else: a tool's body runs inside guarded(), which turns what escapes it into one message
// on `err` and exit code 2.

#include <functional>
#include <iosfwd>
#include <optional>
#include <string_view>

#include "nav/cli/exit_code.hpp"

namespace CLI {
class App;
}

namespace nav::cli {

/// Runs before a failure is reported, e.g. nav-run commanding its drives to zero; what it
/// throws is reported after the failure itself.
using FailureHook = std::function<void()>;

/// Inside a catch block only: runs `on_failure`, then reports the exception in flight on `err`,
/// a nav::Error naming a file as "FILE:LINE:COL: error: ...", anything else as
/// "TOOL: error: ...". Returns ExitCode::bad_input.
int report_failure(std::string_view tool, std::ostream& err, const FailureHook& on_failure);

/// body() (returning an int or an ExitCode), or report_failure() when it throws.
template <class Body>
int guarded(std::string_view tool, std::ostream& err, Body&& body,
            const FailureHook& on_failure = {}) {
  try {
    return static_cast<int>(body());
  } catch (...) {
    return report_failure(tool, err, on_failure);
  }
}

/// app.parse(argc, argv): nullopt when the tool should run, else the exit code (0 after --help,
/// 2 after a usage error, CLI11's message printed).
std::optional<int> parse_command_line(CLI::App& app, int argc, const char* const* argv,
                                      std::ostream& out, std::ostream& err);

}  // namespace nav::cli
