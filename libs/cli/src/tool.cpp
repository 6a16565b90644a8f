#include "tool.hpp"

#include <CLI/CLI.hpp>

#include <exception>
#include <ostream>

#include "nav/core/error.hpp"

namespace nav::cli {
namespace {

void report(std::string_view tool, std::ostream& err, const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const Error& x) {
    if (x.where().file.empty()) err << tool << ": error: ";
    err << x.what() << "\n";
  } catch (const std::exception& x) {
    err << tool << ": error: " << x.what() << "\n";
  } catch (...) {
    err << tool << ": error: unknown exception\n";
  }
}

}  // namespace

int report_failure(std::string_view tool, std::ostream& err, const FailureHook& on_failure) {
  const std::exception_ptr failure = std::current_exception();
  std::exception_ptr hook_failure;
  if (on_failure) {
    try {
      on_failure();
    } catch (...) {
      hook_failure = std::current_exception();
    }
  }
  report(tool, err, failure);
  if (hook_failure) report(tool, err, hook_failure);
  return code(ExitCode::bad_input);
}

std::optional<int> parse_command_line(CLI::App& app, int argc, const char* const* argv,
                                      std::ostream& out, std::ostream& err) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e, out, err) == 0 ? code(ExitCode::ok) : code(ExitCode::bad_input);
  }
  return std::nullopt;
}

}  // namespace nav::cli
