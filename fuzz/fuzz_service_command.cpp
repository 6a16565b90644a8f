// The navigation service's command codec (docs/service.md): any line is either a command or a
// rejection with a reason, never a crash; an accepted command's numbers are finite and in
// range, and it survives format + parse unchanged.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "nav/service/protocol.hpp"

using namespace nav::service;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view line(reinterpret_cast<const char*>(data), size);
  const ParseResult r = parse_command(line);
  if (!r.command) {
    if (r.error.empty()) std::abort();  // a rejection always says why
    return 0;
  }
  if (!r.error.empty() || !r.id || *r.id != r.command->id) std::abort();
  const Command& c = *r.command;
  if (c.kind == CommandKind::go) {
    if (c.goal.name.empty() &&
        (!std::isfinite(c.goal.position.x) || !std::isfinite(c.goal.position.y)))
      std::abort();
    if (c.goal.heading_rad && !std::isfinite(*c.goal.heading_rad)) std::abort();
    if (c.tolerance_mm && !(*c.tolerance_mm >= 1.0 && *c.tolerance_mm <= 500.0)) std::abort();
    if (c.time_limit_s && !(*c.time_limit_s > 0.0)) std::abort();
  }
  if (c.kind == CommandKind::set_pose && !std::isfinite(c.pose.theta_rad)) std::abort();
  if (c.kind == CommandKind::side && c.side != 'A' && c.side != 'B') std::abort();
  const ParseResult back = parse_command(format_command(c));
  if (!back.command || !same_command(c, *back.command)) std::abort();
  return 0;
}
