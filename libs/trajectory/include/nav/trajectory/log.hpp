#pragma once
// The trajectory log: nav-run's `--log` CSV (docs/trajectory-log.md), one header line, then one
// row per control cycle. One writer (nav-run and nav-sim write through it, no allocation per
// row) and one reader (nav-render's trajectory layer, the scenario suite, the soak and the tests
// read through it; columns are found by name, so logs with more columns, or an older log with
// fewer of the optional ones, still read).

#include <cstddef>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "nav/geometry/vec2.hpp"

namespace nav::trajectory {

/// The header nav-run writes (the first nine columns are the CLI contract; more may follow).
const char* header();

/// One cycle as the writer takes it: plain values and C strings, so that formatting a row
/// allocates nothing. NaN marks an absent value (no opponent, no estimate).
struct RowView {
  double t_s = 0.0;
  geometry::Pose pose;  ///< true pose (simulation) or the estimate (robot)
  double v_left_mm_s = 0.0, v_right_mm_s = 0.0;
  double cmd_left_mm_s = 0.0, cmd_right_mm_s = 0.0;
  const char* shape = "";
  geometry::Pose est{NAN, NAN, NAN};  ///< the robot's own estimate (odometry)
  const char* status = "";
  std::size_t leg = 0;
  geometry::Vec2 opponent{NAN, NAN};   ///< an opponent's true centre
  double cycle_ms = NAN;               ///< computation time of the cycle
  double est_sigma_mm = NAN;           ///< 1-σ radius of the estimate's position
  double est_sigma_theta_rad = NAN;    ///< 1-σ of its heading
  double margin_mm = NAN;              ///< the safety margin the collision check used
  const char* localisation = "";       ///< localised / dead-reckoning
  int tracks = 0;                      ///< other robots the tracker holds
  geometry::Vec2 opponent2{NAN, NAN};  ///< a second opponent's true centre
};

/// Formats `row` as one CSV line with its newline into `out` (at least kMaxRowBytes); returns its
/// length. No allocation.
inline constexpr std::size_t kMaxRowBytes = 640;
std::size_t format_row(const RowView& row, char* out, std::size_t capacity);

/// Writes the header, then rows, to a stream the caller owns.
class Writer {
 public:
  explicit Writer(std::ostream& out);
  void write(const RowView& row);

 private:
  std::ostream* out_;
  char buffer_[kMaxRowBytes];
};

/// One row as read back.
struct Row {
  double t_s = 0.0;
  geometry::Pose pose;  ///< true (simulation) or measured pose
  double v_left_mm_s = 0.0, v_right_mm_s = 0.0;
  std::optional<double> cmd_left_mm_s, cmd_right_mm_s;  ///< when logged
  std::string shape;                                    ///< empty when the log has no shape column
  std::optional<geometry::Pose> est;        ///< the robot's estimate, when logged and finite
  std::string status;                       ///< empty when the log has no status column
  std::optional<int> leg;                   ///< when logged
  std::optional<geometry::Vec2> opponent;   ///< opponent centre, when logged and finite
  std::optional<geometry::Vec2> opponent2;  ///< a second opponent's centre, likewise
  std::optional<double> est_sigma_mm;       ///< the estimate's 1-σ radius, likewise
};

struct Trajectory {
  std::string source;  ///< file name, for messages and the legend
  std::vector<Row> rows;
};

/// Parses a trajectory log: a header naming at least t_s, x_mm, y_mm, theta_rad, v_left_mm_s
/// and v_right_mm_s (cmd_*, shape, est_*, status, leg and opp_* are read when present; other
/// columns are ignored), then one row per cycle. Throws nav::Error at `source:LINE:COL` for a
/// missing column, a short or long row, a bad number or no rows.
Trajectory parse_csv(const std::string& text, const std::string& source);
/// Reads and parses a trajectory log file (nav::Error when it cannot be read).
Trajectory read_csv(const std::string& path);

}  // namespace nav::trajectory
