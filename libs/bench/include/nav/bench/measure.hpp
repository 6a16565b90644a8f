#pragma once
// Warm-up, then repeated measurement of one operation in CPU time of the calling thread (the
// machines are shared: a preempted call says nothing about the code), with the percentiles a
// real-time budget needs. One iteration times `batch` consecutive calls and records their mean,
// so operations far shorter than the clock read (~0.3 us) are still measured; percentiles are
// then over batch means.

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "nav/core/cpu_time.hpp"

namespace nav::bench {

/// Keeps a result alive without a store the optimizer could drop (Google Benchmark's trick):
/// the measured call cannot be optimized away.
template <class T>
inline void do_not_optimize(const T& value) {
  asm volatile("" : : "r,m"(value) : "memory");
}

/// CPU time of the calling thread, ns (nav/core/cpu_time.hpp).
using nav::thread_cpu_ns;

struct Summary {
  std::string name;
  double median_ns = 0, p90_ns = 0, p99_ns = 0, max_ns = 0;  ///< per call
  std::int64_t iterations = 0;                               ///< timed iterations
  int batch = 1;                                             ///< calls per iteration
};

/// Percentiles (nearest rank) of per-call times; `ns` is sorted in place. Empty input gives an
/// all-zero summary.
Summary summarize(const std::string& name, std::vector<double>& ns, int batch);

struct MeasureOptions {
  int warmup = 10;         ///< untimed iterations first (caches, branch predictors, page faults)
  int iterations = 1000;   ///< timed iterations at most
  int min_iterations = 3;  ///< ... and at least, whatever max_seconds says
  /// > 0: fewer iterations when the warm-up says they would take longer than this (CPU s).
  double max_seconds = 0;
  int batch = 1;
  /// Progress bar on this stream for measurements expected to run longer than a second.
  std::ostream* progress = nullptr;
};

/// Runs `call(k)` (k counts calls from 0, warm-up included) as the options say and summarises.
Summary measure(const std::string& name, const MeasureOptions& options,
                const std::function<void(std::int64_t)>& call);

/// A one-line text progress bar ("\r  name [#####.....]  50%"), cleared when done. Draws only
/// when enabled; updates at most every percent.
class ProgressBar {
 public:
  ProgressBar(std::ostream* out, std::string label, bool enabled);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;
  void update(double fraction);
  void finish();

 private:
  std::ostream* out_;
  std::string label_;
  bool enabled_;
  int shown_percent_ = -1;
};

}  // namespace nav::bench
