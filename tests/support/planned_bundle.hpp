#pragma once
// A bundled map built in memory as nav-map build makes it, with its planning artefacts (tangent
// graphs, NF grids): for the tests that run the loop (link nav::map_offline and nav::planning).

#include <fstream>
#include <iterator>
#include <string>

#include "nav/map/build.hpp"
#include "nav/map/load.hpp"
#include "nav/planning/artefacts.hpp"

namespace nav::test {

/// The bundle of the map at `relative` (from the source tree), built once per program.
inline map::Bundle build_planned_bundle(const std::string& relative) {
  const std::string path = std::string(NAV_SOURCE_DIR) + "/" + relative;
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  map::Bundle bundle = map::build_bundle(map::load_map_file(path), path, bytes);
  planning::add_planning_artefacts(bundle);
  return bundle;
}

/// maps/eurobot.yaml's, built once.
inline const map::Bundle& planned_eurobot() {
  static const map::Bundle b = build_planned_bundle("maps/eurobot.yaml");
  return b;
}

}  // namespace nav::test
