#pragma once
// The navigation service's wire protocol tablenav-service/1 (docs/service.md): one JSON object
// per line in each direction. This header parses the client's commands (strictly: unknown
// commands and keys, wrong types, out-of-range numbers and over-long lines are rejected with a
// reason, never thrown past parse_command) and names the fields of the replies and events.
// Runs in the service thread only: it allocates.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "nav/dwa/controller.hpp"
#include "nav/geometry/vec2.hpp"

namespace nav::service {

inline constexpr const char* kProtocol = "tablenav-service/1";
/// A line longer than this (bytes, without its newline) is rejected unread.
inline constexpr std::size_t kMaxLineBytes = 4096;

enum class CommandKind {
  hello,      ///< {"cmd":"hello"}: the service describes itself (also sent on connecting)
  go,         ///< "goto"
  cancel,     ///< {"goal_id": N}? (default: the current goal)
  set_shape,  ///< {"shape": S}
  stop,       ///< brake and hold still; the current goal fails as cancelled
  status,     ///< one status event in reply
  set_pose,   ///< {"pose": [x, y, deg]} before the match, at rest
  side,       ///< {"side": "A" | "B"} before the match
  start,      ///< start the match clock
  estop,      ///< emergency stop, for good
};
const char* to_string(CommandKind kind);

/// Where a goto leads: a goal name of the map, or coordinates (mm) with an optional heading.
struct GoalSpec {
  std::string name;  ///< non-empty: a goal of the map
  geometry::Vec2 position;
  std::optional<double> heading_rad;
};

struct Command {
  CommandKind kind = CommandKind::status;
  std::int64_t id = 0;
  // goto
  GoalSpec goal;
  std::optional<std::string> shape;  ///< goto, set_shape
  bool no_reverse = false;
  std::optional<dwa::Ranking> ranking;
  std::optional<double> tolerance_mm, time_limit_s;
  // cancel
  std::optional<std::int64_t> goal_id;
  // set_pose (heading in rad), side
  geometry::Pose pose;
  char side = 'A';
};

struct ParseResult {
  std::optional<Command> command;  ///< set when the line is a valid command
  std::string error;               ///< why not: one line
  /// The command's id when it could be read (a rejection carries it), else none.
  std::optional<std::int64_t> id;
};

/// Parses one line (without its newline). Never throws.
ParseResult parse_command(std::string_view line) noexcept;

/// The command as one line (without a newline) that parse_command reads back unchanged.
std::string format_command(const Command& command);

/// Two commands mean the same (the fields their kind uses).
bool same_command(const Command& a, const Command& b);

}  // namespace nav::service
