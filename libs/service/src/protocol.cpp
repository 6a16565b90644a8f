#include "nav/service/protocol.hpp"

#include <cmath>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <numbers>

namespace nav::service {

using nlohmann::json;

const char* to_string(CommandKind kind) {
  switch (kind) {
    case CommandKind::hello:
      return "hello";
    case CommandKind::go:
      return "goto";
    case CommandKind::cancel:
      return "cancel";
    case CommandKind::set_shape:
      return "set_shape";
    case CommandKind::stop:
      return "stop";
    case CommandKind::status:
      return "status";
    case CommandKind::set_pose:
      return "set_pose";
    case CommandKind::side:
      return "side";
    case CommandKind::start:
      return "start";
    case CommandKind::estop:
      return "estop";
  }
  return "?";
}

namespace {

// A bad field: the message of the rejection.
struct Bad {
  std::string what;
};

// Table coordinates and limits beyond any table: a number past them is a mistake, not a goal.
constexpr double kMaxCoordinate_mm = 100000.0;
constexpr double kMaxTimeLimit_s = 3600.0;

double number(const json& j, const char* key, double lo, double hi) {
  if (!j.is_number()) throw Bad{std::string("'") + key + "' must be a number"};
  const double v = j.get<double>();
  if (!std::isfinite(v) || v < lo || v > hi) {
    throw Bad{std::string("'") + key + "' must be between " + std::to_string(lo) + " and " +
              std::to_string(hi)};
  }
  return v;
}

std::int64_t integer(const json& j, const char* key) {
  if (!j.is_number_integer()) throw Bad{std::string("'") + key + "' must be an integer"};
  return j.get<std::int64_t>();
}

std::string text(const json& j, const char* key) {
  if (!j.is_string()) throw Bad{std::string("'") + key + "' must be a string"};
  std::string s = j.get<std::string>();
  if (s.empty() || s.size() > 64) throw Bad{std::string("'") + key + "' must be 1-64 characters"};
  return s;
}

// [x, y] or [x, y, deg]
void coordinates(const json& j, const char* key, geometry::Vec2& p, std::optional<double>& deg,
                 bool heading_required) {
  if (!j.is_array() || j.size() < 2 || j.size() > 3 || (heading_required && j.size() != 3)) {
    throw Bad{std::string("'") + key + "' must be " +
              (heading_required ? "[x_mm, y_mm, heading_deg]"
                                : "a goal name, [x_mm, y_mm] or [x_mm, y_mm, heading_deg]")};
  }
  p.x = number(j[0], "x", -kMaxCoordinate_mm, kMaxCoordinate_mm);
  p.y = number(j[1], "y", -kMaxCoordinate_mm, kMaxCoordinate_mm);
  if (j.size() == 3) deg = number(j[2], "heading", -3600.0, 3600.0);
}

void only_keys(const json& o, std::initializer_list<const char*> allowed, const char* cmd) {
  for (auto it = o.begin(); it != o.end(); ++it) {
    bool known = it.key() == "cmd" || it.key() == "id";
    for (const char* a : allowed) known = known || it.key() == a;
    if (!known) throw Bad{"unknown key '" + it.key() + "' for " + cmd};
  }
}

const json& need(const json& o, const char* key, const char* cmd) {
  const auto it = o.find(key);
  if (it == o.end()) throw Bad{std::string(cmd) + " needs '" + key + "'"};
  return *it;
}

Command parse_object(const json& o, ParseResult& result) {
  if (!o.is_object()) throw Bad{"a command must be a JSON object"};
  const auto id_it = o.find("id");
  if (id_it == o.end()) throw Bad{"every command needs an integer 'id'"};
  if (!id_it->is_number_integer()) throw Bad{"'id' must be an integer"};
  result.id = id_it->get<std::int64_t>();
  const auto cmd_it = o.find("cmd");
  if (cmd_it == o.end() || !cmd_it->is_string()) throw Bad{"every command needs a string 'cmd'"};
  const std::string cmd = cmd_it->get<std::string>();
  Command c;
  c.id = *result.id;
  if (cmd == "hello" || cmd == "status" || cmd == "stop" || cmd == "start" || cmd == "estop") {
    only_keys(o, {}, cmd.c_str());
    c.kind = cmd == "hello"    ? CommandKind::hello
             : cmd == "status" ? CommandKind::status
             : cmd == "stop"   ? CommandKind::stop
             : cmd == "start"  ? CommandKind::start
                               : CommandKind::estop;
  } else if (cmd == "goto") {
    only_keys(o, {"goal", "shape", "no_reverse", "ranking", "tolerance_mm", "time_limit_s"},
              "goto");
    c.kind = CommandKind::go;
    const json& g = need(o, "goal", "goto");
    if (g.is_string()) {
      c.goal.name = text(g, "goal");
    } else {
      std::optional<double> deg;
      coordinates(g, "goal", c.goal.position, deg, false);
      if (deg) c.goal.heading_rad = *deg * std::numbers::pi / 180.0;
    }
    if (const auto it = o.find("shape"); it != o.end()) c.shape = text(*it, "shape");
    if (const auto it = o.find("no_reverse"); it != o.end()) {
      if (!it->is_boolean()) throw Bad{"'no_reverse' must be true or false"};
      c.no_reverse = it->get<bool>();
    }
    if (const auto it = o.find("ranking"); it != o.end()) {
      c.ranking = dwa::parse_ranking(text(*it, "ranking"));
      if (!c.ranking) throw Bad{"'ranking' must be \"dwa\" or \"gdwa-rhc\""};
    }
    if (const auto it = o.find("tolerance_mm"); it != o.end()) {
      c.tolerance_mm = number(*it, "tolerance_mm", 1.0, 500.0);
    }
    if (const auto it = o.find("time_limit_s"); it != o.end()) {
      c.time_limit_s = number(*it, "time_limit_s", 0.1, kMaxTimeLimit_s);
    }
  } else if (cmd == "cancel") {
    only_keys(o, {"goal_id"}, "cancel");
    c.kind = CommandKind::cancel;
    if (const auto it = o.find("goal_id"); it != o.end()) c.goal_id = integer(*it, "goal_id");
  } else if (cmd == "set_shape") {
    only_keys(o, {"shape"}, "set_shape");
    c.kind = CommandKind::set_shape;
    c.shape = text(need(o, "shape", "set_shape"), "shape");
  } else if (cmd == "set_pose") {
    only_keys(o, {"pose"}, "set_pose");
    c.kind = CommandKind::set_pose;
    geometry::Vec2 p;
    std::optional<double> deg;
    coordinates(need(o, "pose", "set_pose"), "pose", p, deg, true);
    c.pose = {p.x, p.y, *deg * std::numbers::pi / 180.0};
  } else if (cmd == "side") {
    only_keys(o, {"side"}, "side");
    c.kind = CommandKind::side;
    const std::string s = text(need(o, "side", "side"), "side");
    if (s != "A" && s != "B") throw Bad{"'side' must be \"A\" or \"B\""};
    c.side = s[0];
  } else {
    throw Bad{"unknown command '" + cmd.substr(0, 64) +
              "' (hello, goto, cancel, set_shape, stop, status, set_pose, side, start, estop)"};
  }
  return c;
}

}  // namespace

ParseResult parse_command(std::string_view line) noexcept {
  ParseResult result;
  try {
    if (line.size() > kMaxLineBytes) {
      result.error = "line longer than " + std::to_string(kMaxLineBytes) + " bytes";
      return result;
    }
    const json o = json::parse(line.begin(), line.end(), nullptr, /*allow_exceptions=*/false);
    if (o.is_discarded()) {
      result.error = "not JSON";
      return result;
    }
    result.command = parse_object(o, result);
  } catch (const Bad& bad) {
    result.error = bad.what;
  } catch (const std::exception& e) {
    result.error = std::string("bad command: ") + e.what();
  }
  return result;
}

std::string format_command(const Command& c) {
  json j = {{"cmd", to_string(c.kind)}, {"id", c.id}};
  const auto deg = [](double rad) { return rad * 180.0 / std::numbers::pi; };
  switch (c.kind) {
    case CommandKind::go:
      if (!c.goal.name.empty()) {
        j["goal"] = c.goal.name;
      } else {
        j["goal"] = json::array({c.goal.position.x, c.goal.position.y});
        if (c.goal.heading_rad) j["goal"].push_back(deg(*c.goal.heading_rad));
      }
      if (c.shape) j["shape"] = *c.shape;
      if (c.no_reverse) j["no_reverse"] = true;
      if (c.ranking) j["ranking"] = dwa::to_string(*c.ranking);
      if (c.tolerance_mm) j["tolerance_mm"] = *c.tolerance_mm;
      if (c.time_limit_s) j["time_limit_s"] = *c.time_limit_s;
      break;
    case CommandKind::cancel:
      if (c.goal_id) j["goal_id"] = *c.goal_id;
      break;
    case CommandKind::set_shape:
      j["shape"] = c.shape.value_or("");
      break;
    case CommandKind::set_pose:
      j["pose"] = {c.pose.x_mm, c.pose.y_mm, deg(c.pose.theta_rad)};
      break;
    case CommandKind::side:
      j["side"] = std::string(1, c.side);
      break;
    default:
      break;
  }
  return j.dump();
}

bool same_command(const Command& a, const Command& b) {
  if (a.kind != b.kind || a.id != b.id) return false;
  const auto near = [](double x, double y) {
    return std::abs(x - y) <= 1e-9 * (1.0 + std::abs(x));
  };
  switch (a.kind) {
    case CommandKind::go:
      return a.goal.name == b.goal.name && near(a.goal.position.x, b.goal.position.x) &&
             near(a.goal.position.y, b.goal.position.y) &&
             a.goal.heading_rad.has_value() == b.goal.heading_rad.has_value() &&
             (!a.goal.heading_rad || near(*a.goal.heading_rad, *b.goal.heading_rad)) &&
             a.shape == b.shape && a.no_reverse == b.no_reverse && a.ranking == b.ranking &&
             a.tolerance_mm == b.tolerance_mm && a.time_limit_s == b.time_limit_s;
    case CommandKind::cancel:
      return a.goal_id == b.goal_id;
    case CommandKind::set_shape:
      return a.shape == b.shape;
    case CommandKind::set_pose:
      return near(a.pose.x_mm, b.pose.x_mm) && near(a.pose.y_mm, b.pose.y_mm) &&
             near(a.pose.theta_rad, b.pose.theta_rad);
    case CommandKind::side:
      return a.side == b.side;
    default:
      return true;
  }
}

}  // namespace nav::service
