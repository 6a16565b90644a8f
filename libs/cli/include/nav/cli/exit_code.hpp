#pragma once
// Exit codes of every tablenav tool (docs/cli.md).

namespace nav::cli {

enum class ExitCode : int {
  ok = 0,         ///< done (nav-run: the goal reached)
  failed = 1,     ///< the run failed (goal not reached, no path, collision, bus fault)
  bad_input = 2,  ///< bad input or usage
};

constexpr int code(ExitCode c) { return static_cast<int>(c); }

}  // namespace nav::cli
