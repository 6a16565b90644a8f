#pragma once
// Private to nav::cli: the planning step nav-map build runs, and its progress bar.

#include <chrono>
#include <iosfwd>
#include <string>

#include "nav/map/bundle.hpp"

namespace nav::cli {

/// A one-line progress bar on stderr: only when `err` is std::cerr on a terminal, and only once
/// the work has taken more than a second (quiet otherwise, and in tests).
class ProgressBar {
 public:
  ProgressBar(std::ostream& err, std::string label);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;
  void operator()(double fraction);

 private:
  std::ostream& err_;
  std::string label_;
  std::chrono::steady_clock::time_point start_;
  bool enabled_ = false;
  bool shown_ = false;
  int last_percent_ = -1;
};

/// Tangent graphs and NF grids into the bundle (nav::planning), with a summary on `out`.
void add_planning(map::Bundle& bundle, double resolution_mm, double corridor_mm, std::ostream& out,
                  std::ostream& err);

}  // namespace nav::cli
