#include "nav/sensing/json_codec.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <string_view>

namespace nav::sensing {

const char* to_string(JsonError error) {
  switch (error) {
    case JsonError::none:
      return "none";
    case JsonError::syntax:
      return "syntax error";
    case JsonError::not_an_object:
      return "not a JSON object";
    case JsonError::unknown_key:
      return "unknown key";
    case JsonError::duplicate_key:
      return "duplicate key";
    case JsonError::missing_key:
      return "missing key";
    case JsonError::wrong_type:
      return "wrong value type";
    case JsonError::bad_value:
      return "value out of range";
    case JsonError::unknown_type:
      return "unknown message type";
    case JsonError::too_many_robots:
      return "too many robots";
    case JsonError::trailing_data:
      return "data after the object";
    case JsonError::too_long:
      return "datagram too long";
    case JsonError::both_times:
      return "needs exactly one of t and age";
  }
  return "?";
}

namespace {

struct Failure {
  JsonError error;
  const char* at;
};

class Cursor {
 public:
  Cursor(const char* begin, const char* end) : begin_(begin), p_(begin), end_(end) {}

  void skip_ws() {
    while (p_ < end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\n' || *p_ == '\r')) ++p_;
  }
  bool at_end() const { return p_ >= end_; }
  char peek() const { return p_ < end_ ? *p_ : '\0'; }
  bool eat(char c) {
    skip_ws();
    if (p_ < end_ && *p_ == c) {
      ++p_;
      return true;
    }
    return false;
  }
  const char* pos() const { return p_; }
  std::size_t offset(const char* at) const { return static_cast<std::size_t>(at - begin_); }

  /// A string into `buf` (decoded, truncated to `cap`; `len` is the full decoded length).
  bool string(char* buf, std::size_t cap, std::size_t& len) {
    skip_ws();
    if (p_ >= end_ || *p_ != '"') return false;
    ++p_;
    len = 0;
    while (p_ < end_) {
      const unsigned char c = static_cast<unsigned char>(*p_++);
      if (c == '"') return true;
      if (c < 0x20) {  // control characters must be escaped
        --p_;
        return false;
      }
      char out = static_cast<char>(c);
      if (c == '\\') {
        if (p_ >= end_) return false;
        const char e = *p_++;
        switch (e) {
          case '"':
          case '\\':
          case '/':
            out = e;
            break;
          case 'b':
            out = '\b';
            break;
          case 'f':
            out = '\f';
            break;
          case 'n':
            out = '\n';
            break;
          case 'r':
            out = '\r';
            break;
          case 't':
            out = '\t';
            break;
          case 'u':
            for (int i = 0; i < 4; ++i) {
              if (p_ >= end_ || !std::isxdigit(static_cast<unsigned char>(*p_))) return false;
              ++p_;
            }
            out = '?';  // no key of the schema has one: it stays unmatched
            break;
          default:
            return false;
        }
      }
      if (len < cap) buf[len] = out;
      ++len;
    }
    return false;
  }

  /// A JSON number (strict grammar), finite.
  bool number(double& v, bool& in_range) {
    skip_ws();
    const char* start = p_;
    const char* q = p_;
    if (q < end_ && *q == '-') ++q;
    if (q >= end_) return false;
    if (*q == '0') {
      ++q;
    } else if (*q >= '1' && *q <= '9') {
      while (q < end_ && *q >= '0' && *q <= '9') ++q;
    } else {
      return false;
    }
    if (q < end_ && *q == '.') {
      ++q;
      if (q >= end_ || *q < '0' || *q > '9') return false;
      while (q < end_ && *q >= '0' && *q <= '9') ++q;
    }
    if (q < end_ && (*q == 'e' || *q == 'E')) {
      ++q;
      if (q < end_ && (*q == '+' || *q == '-')) ++q;
      if (q >= end_ || *q < '0' || *q > '9') return false;
      while (q < end_ && *q >= '0' && *q <= '9') ++q;
    }
    const auto [ptr, ec] = std::from_chars(start, q, v);
    p_ = q;
    in_range = ec == std::errc() && ptr == q && std::isfinite(v);
    return ec == std::errc() || ec == std::errc::result_out_of_range;
  }

 private:
  const char* begin_;
  const char* p_;
  const char* end_;
};

enum Key : int {
  k_type,
  k_t,
  k_age,
  k_x,
  k_y,
  k_theta,
  k_sigma_xy,
  k_sigma_theta,
  k_robots,
  k_id,
  k_radius,
  k_vx,
  k_vy,
  k_count
};
constexpr const char* kKeyNames[k_count] = {"type",   "t",        "age",         "x",      "y",
                                            "theta",  "sigma_xy", "sigma_theta", "robots", "id",
                                            "radius", "vx",       "vy"};

int key_of(std::string_view name) {
  for (int k = 0; k < k_count; ++k) {
    if (name == kKeyNames[k]) return k;
  }
  return -1;
}

/// The numbers of one JSON object of the schema, by key.
struct Fields {
  bool seen[k_count] = {};
  double value[k_count] = {};
  const char* where[k_count] = {};   ///< the values
  const char* key_at[k_count] = {};  ///< the keys
};

/// A {"key": number, ...} object with keys from `allowed` (a bit mask); `on_special` handles
/// the keys whose values are not numbers (type, robots). Returns false with `fail` set.
template <typename Special>
bool object(Cursor& c, unsigned allowed, Fields& f, Failure& fail, Special&& on_special) {
  if (!c.eat('{')) {
    fail = {JsonError::syntax, c.pos()};
    return false;
  }
  if (c.eat('}')) return true;
  for (;;) {
    c.skip_ws();
    const char* key_at = c.pos();
    char name[16];
    std::size_t len = 0;
    if (!c.string(name, sizeof name, len)) {
      fail = {JsonError::syntax, c.pos()};
      return false;
    }
    const int k = len <= sizeof name ? key_of(std::string_view(name, len)) : -1;
    if (k < 0 || (allowed & (1u << k)) == 0) {
      fail = {JsonError::unknown_key, key_at};
      return false;
    }
    if (f.seen[k]) {
      fail = {JsonError::duplicate_key, key_at};
      return false;
    }
    f.seen[k] = true;
    f.key_at[k] = key_at;
    if (!c.eat(':')) {
      fail = {JsonError::syntax, c.pos()};
      return false;
    }
    c.skip_ws();
    f.where[k] = c.pos();
    if (k == k_type || k == k_robots) {
      if (!on_special(k)) return false;
    } else {
      const char ch = c.peek();
      if (ch != '-' && (ch < '0' || ch > '9')) {
        fail = {ch == '"' || ch == '{' || ch == '[' || ch == 't' || ch == 'f' || ch == 'n'
                    ? JsonError::wrong_type
                    : JsonError::syntax,
                c.pos()};
        return false;
      }
      bool in_range = false;
      if (!c.number(f.value[k], in_range)) {
        fail = {JsonError::syntax, c.pos()};
        return false;
      }
      if (!in_range) {
        fail = {JsonError::bad_value, f.where[k]};
        return false;
      }
    }
    if (c.eat(',')) continue;
    if (c.eat('}')) return true;
    fail = {JsonError::syntax, c.pos()};
    return false;
  }
}

constexpr unsigned bit(int k) { return 1u << k; }

bool positive(const Fields& f, int k, Failure& fail) {
  if (!(f.value[k] > 0.0)) {
    fail = {JsonError::bad_value, f.where[k]};
    return false;
  }
  return true;
}

bool parse(Cursor& c, double receive_s, Message& out, Failure& fail, const char* begin) {
  Fields f;
  char type[16];
  std::size_t type_len = 0;
  RobotsMessage robots;
  const unsigned top = bit(k_type) | bit(k_t) | bit(k_age) | bit(k_x) | bit(k_y) | bit(k_theta) |
                       bit(k_sigma_xy) | bit(k_sigma_theta) | bit(k_robots);
  const auto special = [&](int which) {
    if (which == k_type) {
      if (c.peek() != '"') {
        fail = {JsonError::wrong_type, c.pos()};
        return false;
      }
      if (!c.string(type, sizeof type, type_len)) {
        fail = {JsonError::syntax, c.pos()};
        return false;
      }
      return true;
    }
    // robots: an array of objects
    if (c.peek() != '[') {
      fail = {JsonError::wrong_type, c.pos()};
      return false;
    }
    c.eat('[');
    if (c.eat(']')) return true;
    for (;;) {
      c.skip_ws();
      const char* robot_at = c.pos();
      if (c.peek() != '{') {
        fail = {JsonError::wrong_type, robot_at};
        return false;
      }
      if (robots.count == kMaxRobots) {
        fail = {JsonError::too_many_robots, robot_at};
        return false;
      }
      Fields r;
      const unsigned keys = bit(k_id) | bit(k_x) | bit(k_y) | bit(k_radius) | bit(k_vx) | bit(k_vy);
      if (!object(c, keys, r, fail, [](int) { return false; })) return false;
      for (int k : {k_x, k_y, k_radius}) {
        if (!r.seen[k]) {
          fail = {JsonError::missing_key, robot_at};
          return false;
        }
      }
      if (r.seen[k_vx] != r.seen[k_vy]) {
        fail = {JsonError::missing_key, robot_at};
        return false;
      }
      if (!positive(r, k_radius, fail)) return false;
      RobotReport& rep = robots.robots[robots.count++];
      rep = RobotReport{};
      if (r.seen[k_id]) {
        const double id = r.value[k_id];
        if (!(id >= 0.0 && id <= 2147483647.0) || id != std::floor(id)) {
          fail = {JsonError::bad_value, r.where[k_id]};
          return false;
        }
        rep.id = static_cast<int>(id);
      }
      rep.x_mm = r.value[k_x];
      rep.y_mm = r.value[k_y];
      rep.radius_mm = r.value[k_radius];
      rep.has_velocity = r.seen[k_vx];
      rep.vx_mm_s = r.value[k_vx];
      rep.vy_mm_s = r.value[k_vy];
      if (c.eat(',')) continue;
      if (c.eat(']')) return true;
      fail = {JsonError::syntax, c.pos()};
      return false;
    }
  };
  c.skip_ws();
  if (c.peek() != '{') {
    fail = {c.at_end() ? JsonError::syntax : JsonError::not_an_object, c.pos()};
    return false;
  }
  if (!object(c, top, f, fail, special)) return false;
  c.skip_ws();
  if (!c.at_end()) {
    fail = {JsonError::trailing_data, c.pos()};
    return false;
  }
  if (!f.seen[k_type]) {
    fail = {JsonError::missing_key, begin};
    return false;
  }
  const std::string_view t(type, type_len <= sizeof type ? type_len : 0);
  const bool is_pose = t == "pose", is_robots = t == "robots";
  if (!is_pose && !is_robots) {
    fail = {JsonError::unknown_type, f.where[k_type]};
    return false;
  }
  if (f.seen[k_t] == f.seen[k_age]) {
    fail = {JsonError::both_times, f.seen[k_t] ? f.key_at[k_age] : begin};
    return false;
  }
  if (f.seen[k_age] && !(f.value[k_age] >= 0.0)) {
    fail = {JsonError::bad_value, f.where[k_age]};
    return false;
  }
  const double when = f.seen[k_t] ? f.value[k_t] : receive_s - f.value[k_age];
  // Keys of the other type.
  const int foreign_pose[] = {k_robots};
  const int foreign_robots[] = {k_x, k_y, k_theta, k_sigma_xy, k_sigma_theta};
  if (is_pose) {
    for (int k : foreign_pose) {
      if (f.seen[k]) {
        fail = {JsonError::unknown_key, f.key_at[k]};
        return false;
      }
    }
    for (int k : {k_x, k_y, k_sigma_xy}) {
      if (!f.seen[k]) {
        fail = {JsonError::missing_key, begin};
        return false;
      }
    }
    if (f.seen[k_theta] != f.seen[k_sigma_theta]) {
      fail = {JsonError::missing_key, begin};
      return false;
    }
    if (!positive(f, k_sigma_xy, fail)) return false;
    if (f.seen[k_sigma_theta] && !positive(f, k_sigma_theta, fail)) return false;
    out.kind = MessageKind::pose;
    out.pose = PoseMessage{};
    out.pose.t_s = when;
    out.pose.x_mm = f.value[k_x];
    out.pose.y_mm = f.value[k_y];
    out.pose.has_theta = f.seen[k_theta];
    out.pose.theta_rad = f.value[k_theta];
    out.pose.sigma_xy_mm = f.value[k_sigma_xy];
    out.pose.sigma_theta_rad = f.value[k_sigma_theta];
    return true;
  }
  for (int k : foreign_robots) {
    if (f.seen[k]) {
      fail = {JsonError::unknown_key, f.key_at[k]};
      return false;
    }
  }
  if (!f.seen[k_robots]) {
    fail = {JsonError::missing_key, begin};
    return false;
  }
  out.kind = MessageKind::robots;
  out.robots = robots;
  out.robots.t_s = when;
  return true;
}

/// Appends to a fixed buffer; `ok` goes false (and stays) when it does not fit.
struct Writer {
  char* out;
  std::size_t cap;
  std::size_t len = 0;
  bool ok = true;
  void text(const char* s) {
    const std::size_t n = std::strlen(s);
    if (len + n > cap) {
      ok = false;
      return;
    }
    std::memcpy(out + len, s, n);
    len += n;
  }
  void number(double v) {
    if (!ok) return;
    if (!std::isfinite(v)) v = 0.0;  // JSON has no NaN; the parser rejects nothing finite
    const auto [ptr, ec] = std::to_chars(out + len, out + cap, v);
    if (ec != std::errc()) {
      ok = false;
      return;
    }
    len = static_cast<std::size_t>(ptr - out);
  }
  void field(const char* key, double v) {
    text(",\"");
    text(key);
    text("\":");
    number(v);
  }
};

}  // namespace

JsonParseResult parse_json_message(const char* data, std::size_t size, double receive_s,
                                   Message& out) noexcept {
  Cursor c(data, data + size);
  Failure fail{JsonError::none, data};
  if (parse(c, receive_s, out, fail, data)) return {};
  return {fail.error, static_cast<std::size_t>(fail.at - data)};
}

std::size_t format_json_message(const Message& m, char* out, std::size_t capacity) noexcept {
  Writer w{out, capacity};
  if (m.kind == MessageKind::pose) {
    const PoseMessage& p = m.pose;
    w.text("{\"type\":\"pose\"");
    w.field("t", p.t_s);
    w.field("x", p.x_mm);
    w.field("y", p.y_mm);
    if (p.has_theta) w.field("theta", p.theta_rad);
    w.field("sigma_xy", p.sigma_xy_mm);
    if (p.has_theta) w.field("sigma_theta", p.sigma_theta_rad);
    w.text("}");
  } else if (m.kind == MessageKind::robots) {
    w.text("{\"type\":\"robots\"");
    w.field("t", m.robots.t_s);
    w.text(",\"robots\":[");
    for (std::size_t i = 0; i < m.robots.count && i < kMaxRobots; ++i) {
      const RobotReport& r = m.robots.robots[i];
      w.text(i == 0 ? "{" : ",{");
      if (r.id >= 0) {
        w.text("\"id\":");
        w.number(r.id);
        w.text(",");
      }
      w.text("\"x\":");
      w.number(r.x_mm);
      w.field("y", r.y_mm);
      w.field("radius", r.radius_mm);
      if (r.has_velocity) {
        w.field("vx", r.vx_mm_s);
        w.field("vy", r.vy_mm_s);
      }
      w.text("}");
    }
    w.text("]}");
  } else {
    return 0;
  }
  return w.ok ? w.len : 0;
}

}  // namespace nav::sensing
