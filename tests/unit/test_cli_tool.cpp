// The tool boundary every command line shares (libs/cli/src/tool.hpp): the exit codes, the one
// place exceptions stop, and the failure hook nav-run stops its drives with.
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>

#include <sstream>
#include <stdexcept>

#include "nav/core/error.hpp"
#include "tool.hpp"

using nav::cli::code;
using nav::cli::ExitCode;
using nav::cli::guarded;

TEST(ExitCode, TheContract) {
  EXPECT_EQ(code(ExitCode::ok), 0);
  EXPECT_EQ(code(ExitCode::failed), 1);
  EXPECT_EQ(code(ExitCode::bad_input), 2);
}

TEST(Guarded, ReturnsTheBodysCode) {
  std::ostringstream err;
  EXPECT_EQ(guarded("nav-x", err, [] { return ExitCode::failed; }), 1);
  EXPECT_EQ(guarded("nav-x", err, [] { return 0; }), 0);
  EXPECT_EQ(err.str(), "");
}

TEST(Guarded, ErrorsBecomeOneMessageAndExit2) {
  std::ostringstream err;
  EXPECT_EQ(guarded("nav-x", err, []() -> int { throw nav::Error("bad option"); }), 2);
  EXPECT_EQ(err.str(), "nav-x: error: bad option\n");
  err.str("");
  EXPECT_EQ(guarded("nav-x", err,
                    []() -> int {
                      throw nav::Error(nav::SourceLocation{"m.yaml", 3, 7}, "no");
                    }),
            2);
  EXPECT_EQ(err.str(), "m.yaml:3:7: error: no\n");
  err.str("");
  EXPECT_EQ(guarded("nav-x", err, []() -> int { throw std::runtime_error("disk full"); }), 2);
  EXPECT_EQ(err.str(), "nav-x: error: disk full\n");
  err.str("");
  EXPECT_EQ(guarded("nav-x", err, []() -> int { throw 42; }), 2);
  EXPECT_EQ(err.str(), "nav-x: error: unknown exception\n");
}

TEST(Guarded, TheFailureHookRunsFirstAndOnlyOnFailure) {
  std::ostringstream err;
  int calls = 0;
  const auto hook = [&] {
    ++calls;
    err << "[hook]";
  };
  EXPECT_EQ(guarded(
                "nav-x", err, [] { return 0; }, hook),
            0);
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(guarded(
                "nav-x", err, []() -> int { throw nav::Error("lost"); }, hook),
            2);
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(err.str(), "[hook]nav-x: error: lost\n");
}

TEST(Guarded, AThrowingHookIsReportedAfterTheFailure) {
  std::ostringstream err;
  EXPECT_EQ(guarded(
                "nav-x", err, []() -> int { throw nav::Error("first"); },
                [] { throw std::runtime_error("second"); }),
            2);
  EXPECT_EQ(err.str(), "nav-x: error: first\nnav-x: error: second\n");
}

TEST(ParseCommandLine, HelpIs0UsageErrorIs2) {
  std::ostringstream out, err;
  int n = 0;
  CLI::App app{"test", "nav-x"};
  app.add_option("-n", n);
  const char* ok[] = {"nav-x", "-n", "3"};
  EXPECT_FALSE(nav::cli::parse_command_line(app, 3, ok, out, err));
  EXPECT_EQ(n, 3);
  const char* help[] = {"nav-x", "--help"};
  EXPECT_EQ(nav::cli::parse_command_line(app, 2, help, out, err), 0);
  const char* bad[] = {"nav-x", "-n", "x"};
  EXPECT_EQ(nav::cli::parse_command_line(app, 3, bad, out, err), 2);
}
