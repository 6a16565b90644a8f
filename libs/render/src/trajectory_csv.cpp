// The trajectory log of nav-run (docs/cli.md: CSV, a header line, one row per cycle), read for the
// `trajectory` layer. Columns are found by name, so more columns, or columns in another order,
// are fine; every error names the file, line and column.

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "nav/core/error.hpp"
#include "nav/render/render.hpp"

namespace nav::render {

namespace {

struct Field {
  std::string_view text;
  int column = 1;  // 1-based character column of the field's start
};

std::vector<Field> split_fields(std::string_view line) {
  std::vector<Field> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    const std::size_t end = comma == std::string_view::npos ? line.size() : comma;
    out.push_back({line.substr(start, end - start), static_cast<int>(start) + 1});
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
    s.remove_suffix(1);
  }
  return s;
}

// A finite number, or NaN when allow_nan and the field says nan (an absent opponent).
bool parse_number(std::string_view text, bool allow_nan, double& out) {
  const std::string s(trim(text));
  if (s.empty()) return false;
  if (allow_nan && (s == "nan" || s == "-nan" || s == "NaN")) {
    out = std::nan("");
    return true;
  }
  char* end = nullptr;
  errno = 0;
  out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && errno != ERANGE && std::isfinite(out);
}

}  // namespace

Trajectory parse_trajectory_csv(const std::string& text, const std::string& source) {
  Trajectory traj;
  traj.source = source;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  auto fail = [&](int line_at, int column, const std::string& message) {
    throw Error(SourceLocation{source, line_at, column}, message);
  };
  // ---- header
  std::vector<std::string> names;
  while (std::getline(in, line)) {
    ++line_no;
    if (!trim(line).empty()) break;
  }
  if (trim(line).empty()) fail(0, 0, "empty trajectory log: expected a CSV header line");
  for (const Field& f : split_fields(line)) names.emplace_back(trim(f.text));
  auto index_of = [&](const char* name) -> int {
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == name) return static_cast<int>(i);
    }
    return -1;
  };
  const char* required[] = {"t_s", "x_mm", "y_mm", "theta_rad", "v_left_mm_s", "v_right_mm_s"};
  int req[6];
  for (int i = 0; i < 6; ++i) {
    req[i] = index_of(required[i]);
    if (req[i] < 0) {
      fail(line_no, 1,
           std::string("the header has no column '") + required[i] +
               "' (a nav-run --log file starts with t_s,x_mm,y_mm,theta_rad,v_left_mm_s,"
               "v_right_mm_s,...)");
    }
  }
  const int shape_col = index_of("shape");
  const int est[3] = {index_of("est_x_mm"), index_of("est_y_mm"), index_of("est_theta_rad")};
  const bool has_est = est[0] >= 0 && est[1] >= 0 && est[2] >= 0;
  const int opp[2] = {index_of("opp_x_mm"), index_of("opp_y_mm")};
  const bool has_opp = opp[0] >= 0 && opp[1] >= 0;
  const int header_line = line_no;

  // ---- rows
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    const std::vector<Field> fields = split_fields(line);
    if (fields.size() != names.size()) {
      fail(line_no, 1,
           "expected " + std::to_string(names.size()) + " fields as in the header, got " +
               std::to_string(fields.size()));
    }
    auto number = [&](int col, bool allow_nan = false) {
      double v = 0.0;
      const Field& f = fields[static_cast<std::size_t>(col)];
      if (!parse_number(f.text, allow_nan, v)) {
        fail(line_no, f.column,
             "column '" + names[static_cast<std::size_t>(col)] + "': '" + std::string(f.text) +
                 "' is not a finite number");
      }
      return v;
    };
    TrajectoryRow r;
    r.t_s = number(req[0]);
    r.pose = {number(req[1]), number(req[2]), number(req[3])};
    r.v_left_mm_s = number(req[4]);
    r.v_right_mm_s = number(req[5]);
    if (shape_col >= 0)
      r.shape = std::string(trim(fields[static_cast<std::size_t>(shape_col)].text));
    if (has_est) r.est = geometry::Pose{number(est[0]), number(est[1]), number(est[2])};
    if (has_opp) {
      const double ox = number(opp[0], true), oy = number(opp[1], true);
      if (std::isfinite(ox) && std::isfinite(oy)) r.opponent = geometry::Vec2{ox, oy};
    }
    traj.rows.push_back(std::move(r));
  }
  if (traj.rows.empty()) fail(header_line, 0, "the trajectory log has a header but no rows");
  return traj;
}

Trajectory read_trajectory_csv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw Error(SourceLocation{path, 0, 0},
                std::string("cannot read the trajectory log: ") + std::strerror(errno));
  }
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return parse_trajectory_csv(bytes.str(), path);
}

}  // namespace nav::render
