#include "nav/geometry/parse.hpp"

#include <charconv>
#include <cmath>
#include <numbers>
#include <string>

#include "nav/core/error.hpp"

namespace nav::geometry {
namespace {

// deg * pi / 180, in this order: the tools converted so before, and the other order differs in
// the last bit for some angles.
double to_rad(double deg) { return deg * std::numbers::pi / 180.0; }

bool is_blank(char c) { return c == ' ' || c == '\t'; }

// One field: blanks, an optional sign, a decimal number, blanks; nothing else.
std::optional<double> parse_field(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  // from_chars takes '-' but not '+'; a second sign ("+-1") or a blank after the sign stays an
  // error.
  if (!s.empty() && s.front() == '+') {
    s.remove_prefix(1);
    if (!s.empty() && s.front() == '-') return std::nullopt;
  }
  if (s.empty() || s.front() == '+' || is_blank(s.front())) return std::nullopt;
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

[[noreturn]] void fail(std::string_view text, std::string_view option, const char* expected) {
  throw Error(std::string(option) + " '" + std::string(text) + "': expected " + expected);
}

}  // namespace

std::optional<std::vector<double>> parse_numbers(std::string_view text, std::size_t count) {
  std::vector<double> out;
  for (;;) {
    const std::size_t comma = text.find(',');
    const std::optional<double> v = parse_field(text.substr(0, comma));
    if (!v) return std::nullopt;
    out.push_back(*v);
    if (comma == std::string_view::npos) break;
    text.remove_prefix(comma + 1);
  }
  if (out.size() != count) return std::nullopt;
  return out;
}

std::optional<Vec2> try_parse_point(std::string_view text) {
  const auto v = parse_numbers(text, 2);
  if (!v) return std::nullopt;
  return Vec2{(*v)[0], (*v)[1]};
}

std::optional<Pose> try_parse_pose(std::string_view text) {
  const auto v = parse_numbers(text, 3);
  if (!v) return std::nullopt;
  return Pose{(*v)[0], (*v)[1], to_rad((*v)[2])};
}

std::optional<PointOrPose> try_parse_point_or_pose(std::string_view text) {
  if (const auto p = try_parse_point(text)) return PointOrPose{{p->x, p->y, 0.0}, false};
  if (const auto p = try_parse_pose(text)) return PointOrPose{*p, true};
  return std::nullopt;
}

Vec2 parse_point(std::string_view text, std::string_view option) {
  if (const auto p = try_parse_point(text)) return *p;
  fail(text, option, "X,Y (mm)");
}

Pose parse_pose(std::string_view text, std::string_view option) {
  if (const auto p = try_parse_pose(text)) return *p;
  fail(text, option, "X,Y,DEG (mm, mm, degrees)");
}

PointOrPose parse_point_or_pose(std::string_view text, std::string_view option) {
  if (const auto p = try_parse_point_or_pose(text)) return *p;
  fail(text, option, "X,Y (mm) or X,Y,DEG (mm, mm, degrees)");
}

}  // namespace nav::geometry
