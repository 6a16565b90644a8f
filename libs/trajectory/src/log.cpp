// The trajectory log (docs/trajectory-log.md): the writer's fixed format, and the reader that
// finds columns by name, so more columns, or columns in another order, are fine; every error
// names the file, line and column.

#include "nav/trajectory/log.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <ostream>
#include <sstream>

#include "nav/core/error.hpp"

namespace nav::trajectory {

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

// A finite number, or NaN when allow_nan and the field says nan or is empty (an absent
// opponent or estimate).
bool parse_number(std::string_view text, bool allow_nan, double& out) {
  const std::string s(trim(text));
  if (allow_nan && (s.empty() || s == "nan" || s == "-nan" || s == "NaN")) {
    out = std::nan("");
    return true;
  }
  char* end = nullptr;
  errno = 0;
  out = std::strtod(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size() && errno != ERANGE && std::isfinite(out);
}

}  // namespace

const char* header() {
  return "t_s,x_mm,y_mm,theta_rad,v_left_mm_s,v_right_mm_s,cmd_left_mm_s,cmd_right_mm_s,shape,"
         "est_x_mm,est_y_mm,est_theta_rad,status,leg,opp_x_mm,opp_y_mm,cycle_ms,est_sigma_mm,"
         "est_sigma_theta_rad,margin_mm,localisation,tracks,opp2_x_mm,opp2_y_mm";
}

std::size_t format_row(const RowView& r, char* out, std::size_t capacity) {
  const int n = std::snprintf(
      out, capacity,
      "%.3f,%.3f,%.3f,%.6f,%.2f,%.2f,%.2f,%.2f,%s,%.3f,%.3f,%.6f,%s,%zu,%.1f,%.1f,%.3f,%.2f,%.5f,"
      "%.1f,%s,%d,%.1f,%.1f\n",
      r.t_s, r.pose.x_mm, r.pose.y_mm, r.pose.theta_rad, r.v_left_mm_s, r.v_right_mm_s,
      r.cmd_left_mm_s, r.cmd_right_mm_s, r.shape, r.est.x_mm, r.est.y_mm, r.est.theta_rad, r.status,
      r.leg, r.opponent.x, r.opponent.y, r.cycle_ms, r.est_sigma_mm, r.est_sigma_theta_rad,
      r.margin_mm, r.localisation, r.tracks, r.opponent2.x, r.opponent2.y);
  if (n < 0) return 0;
  return std::min(static_cast<std::size_t>(n), capacity == 0 ? 0 : capacity - 1);
}

Writer::Writer(std::ostream& out) : out_(&out) { *out_ << header() << "\n"; }

void Writer::write(const RowView& row) {
  const std::size_t n = format_row(row, buffer_, sizeof buffer_);
  out_->write(buffer_, static_cast<std::streamsize>(n));
}

Trajectory parse_csv(const std::string& text, const std::string& source) {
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
  const int cmd[2] = {index_of("cmd_left_mm_s"), index_of("cmd_right_mm_s")};
  const int shape_col = index_of("shape");
  const int status_col = index_of("status");
  const int leg_col = index_of("leg");
  const int est[3] = {index_of("est_x_mm"), index_of("est_y_mm"), index_of("est_theta_rad")};
  const bool has_est = est[0] >= 0 && est[1] >= 0 && est[2] >= 0;
  const int opp[2] = {index_of("opp_x_mm"), index_of("opp_y_mm")};
  const bool has_opp = opp[0] >= 0 && opp[1] >= 0;
  const int opp2[2] = {index_of("opp2_x_mm"), index_of("opp2_y_mm")};
  const bool has_opp2 = opp2[0] >= 0 && opp2[1] >= 0;
  const int sigma_col = index_of("est_sigma_mm");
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
    Row r;
    r.t_s = number(req[0]);
    r.pose = {number(req[1]), number(req[2]), number(req[3])};
    r.v_left_mm_s = number(req[4]);
    r.v_right_mm_s = number(req[5]);
    const auto text_of = [&](int col) {
      return std::string(trim(fields[static_cast<std::size_t>(col)].text));
    };
    if (cmd[0] >= 0 && cmd[1] >= 0) {
      r.cmd_left_mm_s = number(cmd[0]);
      r.cmd_right_mm_s = number(cmd[1]);
    }
    if (shape_col >= 0) r.shape = text_of(shape_col);
    if (status_col >= 0) r.status = text_of(status_col);
    if (leg_col >= 0 && !text_of(leg_col).empty()) {
      // A leg index: a whole number an int holds (a cast of 1e300 would be undefined).
      const double leg = number(leg_col);
      if (leg < 0 || leg > 1e6 || leg != std::floor(leg)) {
        const Field& f = fields[static_cast<std::size_t>(leg_col)];
        fail(line_no, f.column,
             "column 'leg': '" + std::string(trim(f.text)) +
                 "' is not a leg index (a whole number from 0)");
      }
      r.leg = static_cast<int>(leg);
    }
    if (has_est) {
      const geometry::Pose e{number(est[0], true), number(est[1], true), number(est[2], true)};
      if (std::isfinite(e.x_mm) && std::isfinite(e.y_mm) && std::isfinite(e.theta_rad)) r.est = e;
    }
    if (has_opp) {
      const double ox = number(opp[0], true), oy = number(opp[1], true);
      if (std::isfinite(ox) && std::isfinite(oy)) r.opponent = geometry::Vec2{ox, oy};
    }
    if (has_opp2) {
      const double ox = number(opp2[0], true), oy = number(opp2[1], true);
      if (std::isfinite(ox) && std::isfinite(oy)) r.opponent2 = geometry::Vec2{ox, oy};
    }
    if (sigma_col >= 0) {
      const double sigma = number(sigma_col, true);
      if (std::isfinite(sigma)) r.est_sigma_mm = sigma;
    }
    traj.rows.push_back(std::move(r));
  }
  if (traj.rows.empty()) fail(header_line, 0, "the trajectory log has a header but no rows");
  return traj;
}

Trajectory read_csv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw Error(SourceLocation{path, 0, 0},
                std::string("cannot read the trajectory log: ") + std::strerror(errno));
  }
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return parse_csv(bytes.str(), path);
}

}  // namespace nav::trajectory
