#include <csignal>
#include <iostream>

#include "nav/cli/nav_cmd.hpp"

namespace {
volatile std::sig_atomic_t g_interrupt = 0;
extern "C" void on_signal(int) { g_interrupt = 1; }
}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  return nav::cli::nav_cmd_main(argc, argv, std::cout, std::cerr, &g_interrupt);
}
