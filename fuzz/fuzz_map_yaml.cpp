// tablenav-map/1 YAML (nav-map check/build, nav-sim MAP): load_map_string with its exact
// validation (CGAL predicates).
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "nav/map/load.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  nav::fuzz::expect_only_nav_errors([&] { (void)nav::map::load_map_string(text, "map.yaml"); });
  return 0;
}
