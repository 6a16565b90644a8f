#pragma once
// What every nav-bench benchmark produces, and its text and JSON forms (private to nav::cli).

#include <string>
#include <utility>
#include <vector>

#include "nav/bench/machine.hpp"
#include "nav/bench/measure.hpp"

namespace nav::cli::bench_detail {

struct Ratio {
  std::string name, reference;
  double speedup = 0;  ///< reference median / name median: > 1 means name is faster
};

struct Report {
  std::string benchmark, input, shape;
  bench::Machine machine;
  std::string counts_note;  ///< one line: what the counts mean
  std::vector<bench::Summary> results;
  std::vector<Ratio> ratios;
  std::vector<std::pair<std::string, double>> counts;  ///< in print order

  const bench::Summary* find(const std::string& name) const;
  /// Adds the ratio of `reference`'s median to `name`'s (both must be among the results).
  void add_ratio(const std::string& name, const std::string& reference);
};

std::string to_text(const Report& report);
std::string to_json(const Report& report);  ///< one document, docs/nav-bench.schema.json

}  // namespace nav::cli::bench_detail
