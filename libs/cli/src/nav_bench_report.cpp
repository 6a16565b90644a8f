#include "nav_bench_report.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

namespace nav::cli::bench_detail {

const bench::Summary* Report::find(const std::string& name) const {
  for (const bench::Summary& s : results) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

void Report::add_ratio(const std::string& name, const std::string& reference) {
  const bench::Summary *a = find(name), *b = find(reference);
  if (a == nullptr || b == nullptr || !(a->median_ns > 0)) return;
  ratios.push_back({name, reference, b->median_ns / a->median_ns});
}

namespace {

// Durations with a unit that keeps three or four significant digits readable.
std::string duration(double ns) {
  char text[32];
  if (ns < 1e4) {
    std::snprintf(text, sizeof text, "%.1f ns", ns);
  } else if (ns < 1e7) {
    std::snprintf(text, sizeof text, "%.2f us", ns / 1e3);
  } else {
    std::snprintf(text, sizeof text, "%.2f ms", ns / 1e6);
  }
  return text;
}

}  // namespace

std::string to_text(const Report& r) {
  std::ostringstream o;
  o << "nav-bench " << r.benchmark << ": " << r.input;
  if (!r.shape.empty()) o << ", shape " << r.shape;
  o << "\n" << bench::describe(r.machine) << "\n";
  o << "timer: CPU time of the measuring thread, per call; an iteration times 'batch' calls\n\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-24s %12s %12s %12s %12s %10s %6s\n", "name", "median", "p90",
                "p99", "max", "iterations", "batch");
  o << line;
  for (const bench::Summary& s : r.results) {
    std::snprintf(line, sizeof line, "%-24s %12s %12s %12s %12s %10lld %6d\n", s.name.c_str(),
                  duration(s.median_ns).c_str(), duration(s.p90_ns).c_str(),
                  duration(s.p99_ns).c_str(), duration(s.max_ns).c_str(),
                  static_cast<long long>(s.iterations), s.batch);
    o << line;
  }
  if (!r.ratios.empty()) {
    o << "\nratios (median of the reference / median; > 1: faster than the reference)\n";
    for (const Ratio& x : r.ratios) {
      std::snprintf(line, sizeof line, "  %-24s vs %-18s %8.2fx\n", x.name.c_str(),
                    x.reference.c_str(), x.speedup);
      o << line;
    }
  }
  if (!r.counts.empty()) {
    o << "\ncounts";
    if (!r.counts_note.empty()) o << " (" << r.counts_note << ")";
    o << "\n";
    for (const auto& [name, value] : r.counts) {
      std::snprintf(line, sizeof line, "  %-40s %12.6g\n", name.c_str(), value);
      o << line;
    }
  }
  return o.str();
}

std::string to_json(const Report& r) {
  nlohmann::ordered_json j;
  j["format"] = "tablenav-bench/1";
  j["benchmark"] = r.benchmark;
  j["input"] = r.input;
  j["shape"] = r.shape;
  j["timer"] = "thread-cpu";
  j["machine"] = {
      {"cpu", r.machine.cpu},
      {"cores", r.machine.cores},
      {"load_average", {r.machine.load_1min, r.machine.load_5min, r.machine.load_15min}}};
  j["results"] = nlohmann::ordered_json::array();
  for (const bench::Summary& s : r.results) {
    j["results"].push_back({{"name", s.name},
                            {"median_ns", s.median_ns},
                            {"p90_ns", s.p90_ns},
                            {"p99_ns", s.p99_ns},
                            {"max_ns", s.max_ns},
                            {"iterations", s.iterations},
                            {"batch", s.batch}});
  }
  j["ratios"] = nlohmann::ordered_json::array();
  for (const Ratio& x : r.ratios) {
    j["ratios"].push_back({{"name", x.name}, {"reference", x.reference}, {"speedup", x.speedup}});
  }
  j["counts"] = nlohmann::ordered_json::object();
  for (const auto& [name, value] : r.counts) j["counts"][name] = value;
  j["counts_note"] = r.counts_note;
  return j.dump(2) + "\n";
}

}  // namespace nav::cli::bench_detail
