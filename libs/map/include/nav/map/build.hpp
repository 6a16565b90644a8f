#pragma once
// Building the bundle from a validated map: decomposition, expansion per robot shape.
// Offline (nav::map_offline links CGAL through nav::geometry_exact).

#include <string>

#include "nav/map/bundle.hpp"

namespace nav::map {

struct BuildOptions {
  BuildParameters parameters;
};

/// Decomposes every obstacle, adds the table borders, and expands every piece for every robot
/// shape. `source_path` and `source_bytes` identify the map file (its SHA-256 goes in the bundle).
Bundle build_bundle(const Map& map, const std::string& source_path, const std::string& source_bytes,
                    const BuildOptions& options = {});

}  // namespace nav::map
