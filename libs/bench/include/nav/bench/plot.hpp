#pragma once
// Log-log line plots of cost against size (PNG, Cairo), so the growth order shows as a slope:
// decade grid, axis titles with units, a legend, optional horizontal budget lines.

#include <string>
#include <vector>

namespace nav::bench {

struct Series {
  std::string name;
  std::vector<double> x, y;  ///< same length; points with x <= 0 or y <= 0 are skipped
};

struct HorizontalLine {
  std::string label;
  double y = 0;
};

struct Plot {
  std::string title;
  std::string x_title;  ///< with its unit, e.g. "obstacles on the table (count)"
  std::string y_title;  ///< e.g. "median CPU time per call"
  /// y values are durations in ns: tick labels carry their unit (500 ns, 2 us, 20 ms, 1 s).
  bool y_is_time_ns = false;
  std::vector<Series> series;
  std::vector<HorizontalLine> lines;
};

/// Writes the plot as a PNG (900 x 600 px) atomically (nav/core/atomic_file.hpp). Throws
/// nav::Error on failure or when no series has a plottable point.
void write_plot_png(const Plot& plot, const std::string& path);

}  // namespace nav::bench
