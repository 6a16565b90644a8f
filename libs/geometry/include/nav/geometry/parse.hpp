#pragma once
// The one parser of points and poses on tool command lines ("X,Y" in mm, "X,Y,DEG" with the
// heading in degrees), so every tool accepts the same spellings. Accepted: numbers separated by
// commas, spaces or tabs around each, an optional sign ('+' or '-'), decimal digits with an
// optional fraction and exponent ("1", "-2.5", "+3e2", ".5"). Rejected: empty fields, hex,
// inf, nan, values out of the range of a double, anything after the last number.

#include <optional>
#include <string_view>
#include <vector>

#include "nav/geometry/vec2.hpp"

namespace nav::geometry {

/// Exactly `count` comma-separated finite numbers, or nullopt.
std::optional<std::vector<double>> parse_numbers(std::string_view text, std::size_t count);

std::optional<Vec2> try_parse_point(std::string_view text);  ///< "X,Y" (mm)
std::optional<Pose> try_parse_pose(std::string_view text);   ///< "X,Y,DEG" (mm, mm, degrees)

/// "X,Y" or "X,Y,DEG": a goal with or without a final heading (0 without).
struct PointOrPose {
  Pose pose;
  bool has_heading = false;
};
std::optional<PointOrPose> try_parse_point_or_pose(std::string_view text);

/// The same, throwing nav::Error "OPTION 'TEXT': expected X,Y (mm)" (or the pose's form) when
/// the text is not one; `option` names the option in the message.
Vec2 parse_point(std::string_view text, std::string_view option);
Pose parse_pose(std::string_view text, std::string_view option);
PointOrPose parse_point_or_pose(std::string_view text, std::string_view option);

}  // namespace nav::geometry
