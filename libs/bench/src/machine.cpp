#include "nav/bench/machine.hpp"

#include <cstdio>
#include <fstream>
#include <thread>

namespace nav::bench {

Machine current_machine() {
  Machine m;
  m.cpu = "unknown";
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) {
        const auto start = line.find_first_not_of(" \t", colon + 1);
        if (start != std::string::npos) m.cpu = line.substr(start);
      }
      break;
    }
  }
  m.cores = static_cast<int>(std::thread::hardware_concurrency());
  std::ifstream loadavg("/proc/loadavg");
  double a = -1, b = -1, c = -1;
  if (loadavg >> a >> b >> c) {
    m.load_1min = a;
    m.load_5min = b;
    m.load_15min = c;
  }
  return m;
}

std::string describe(const Machine& m) {
  char load[64] = "unknown";
  if (m.load_1min >= 0) {
    std::snprintf(load, sizeof load, "%.2f %.2f %.2f", m.load_1min, m.load_5min, m.load_15min);
  }
  return "machine: " + m.cpu + ", " + std::to_string(m.cores) + " cores, load average " + load;
}

}  // namespace nav::bench
