#pragma once
// Loading and validating tablenav-map/1 YAML. Every problem is a nav::Error whose message is
// "FILE:LINE:COL: error: what is wrong and what is expected"; never a yaml-cpp message or a crash.

#include <string>

#include "nav/map/map.hpp"

namespace nav::map {

/// Reads and validates the map file at `path`. Throws nav::Error on the first problem.
Map load_map_file(const std::string& path);
/// Same for YAML text already in memory; `file_name` is used in messages.
Map load_map_string(const std::string& yaml_text, const std::string& file_name);

}  // namespace nav::map
