#include "nav/bench/measure.hpp"

#include <algorithm>
#include <cmath>
#include <ostream>

namespace nav::bench {

Summary summarize(const std::string& name, std::vector<double>& ns, int batch) {
  Summary s;
  s.name = name;
  s.batch = batch;
  s.iterations = static_cast<std::int64_t>(ns.size());
  if (ns.empty()) return s;
  std::sort(ns.begin(), ns.end());
  // Nearest rank: the smallest value with at least q of the samples at or below it.
  const auto rank = [&](double q) {
    const auto n = static_cast<double>(ns.size());
    const auto k = static_cast<std::size_t>(std::max(1.0, std::ceil(q * n))) - 1;
    return ns[std::min(k, ns.size() - 1)];
  };
  s.median_ns = rank(0.50);
  s.p90_ns = rank(0.90);
  s.p99_ns = rank(0.99);
  s.max_ns = ns.back();
  return s;
}

Summary measure(const std::string& name, const MeasureOptions& o,
                const std::function<void(std::int64_t)>& call) {
  const int batch = std::max(1, o.batch);
  std::int64_t k = 0;
  const double w0 = thread_cpu_ns();
  for (int i = 0; i < o.warmup; ++i) {
    for (int b = 0; b < batch; ++b) call(k++);
  }
  const double warm_ns = thread_cpu_ns() - w0;
  // Estimate of one iteration from the warm-up (or from the first timed iteration without one).
  double per_iteration_ns = o.warmup > 0 ? warm_ns / o.warmup : 0.0;
  int iterations = std::max(1, o.iterations);
  const auto plan = [&] {
    if (o.max_seconds > 0 && per_iteration_ns > 0) {
      const double fit = o.max_seconds * 1e9 / per_iteration_ns;
      if (fit < iterations) {
        iterations = std::max(std::min(o.min_iterations, iterations), static_cast<int>(fit));
      }
    }
  };
  plan();
  std::vector<double> ns;
  ns.reserve(static_cast<std::size_t>(iterations));
  ProgressBar bar(o.progress, name, per_iteration_ns * iterations > 1e9);
  for (int i = 0; i < iterations; ++i) {
    const double t0 = thread_cpu_ns();
    for (int b = 0; b < batch; ++b) call(k++);
    const double dt = thread_cpu_ns() - t0;
    ns.push_back(dt / batch);
    if (i == 0 && o.warmup == 0) {
      per_iteration_ns = dt;
      plan();
    }
    bar.update(static_cast<double>(i + 1) / iterations);
  }
  bar.finish();
  return summarize(name, ns, batch);
}

ProgressBar::ProgressBar(std::ostream* out, std::string label, bool enabled)
    : out_(out), label_(std::move(label)), enabled_(enabled && out != nullptr) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(double fraction) {
  if (!enabled_) return;
  const int percent = static_cast<int>(std::clamp(fraction, 0.0, 1.0) * 100.0);
  if (percent == shown_percent_) return;
  shown_percent_ = percent;
  constexpr int width = 30;
  const int filled = percent * width / 100;
  *out_ << "\r  " << label_ << " [" << std::string(static_cast<std::size_t>(filled), '#')
        << std::string(static_cast<std::size_t>(width - filled), '.') << "] " << percent << "%"
        << std::flush;
}

void ProgressBar::finish() {
  if (!enabled_) return;
  enabled_ = false;
  // Clear the bar's line so results printed after it start clean.
  *out_ << "\r" << std::string(label_.size() + 45, ' ') << "\r" << std::flush;
}

}  // namespace nav::bench
