#pragma once
// The machine a measurement ran on, printed with every result: CPU model, hardware threads and
// the load average (the machines are shared; a loaded machine explains a slow run).

#include <string>

namespace nav::bench {

struct Machine {
  std::string cpu;  ///< "model name" of /proc/cpuinfo, "unknown" where there is none
  int cores = 0;    ///< hardware threads (std::thread::hardware_concurrency)
  double load_1min = -1, load_5min = -1, load_15min = -1;  ///< /proc/loadavg; -1 unknown
};

/// Reads the machine description now (the load average changes during a run).
Machine current_machine();

/// "machine: CPU, N cores, load average a b c" (one line, no newline).
std::string describe(const Machine& machine);

}  // namespace nav::bench
