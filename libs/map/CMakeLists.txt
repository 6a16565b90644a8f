# nav::map — runtime-safe: the map model and the artefact bundle (read/write, SHA-256 checks).
# No CGAL and no YAML: nav-run loads bundles on the robot with this alone.
find_package(OpenSSL REQUIRED)
nav_library(map
  SOURCES src/map.cpp src/symmetry.cpp src/bundle.cpp src/digest.cpp src/npy.cpp
  DEPS nav::geometry nav::core
  PRIVATE_DEPS nlohmann_json::nlohmann_json OpenSSL::Crypto)

if(NOT NAV_OFFLINE_TOOLS)
  return()  # the robot's build: bundles only, no map YAML, no CGAL
endif()

# nav::map_offline — map YAML loading and validation (exact predicates) and bundle building
# (decomposition, expansion). Links CGAL through nav::geometry_exact.
nav_library(map_offline
  SOURCES src/load.cpp src/build.cpp
  DEPS nav::map
  PRIVATE_DEPS nav::geometry_exact nav::yamlio yaml-cpp)
target_compile_definitions(nav_map_offline PRIVATE NAV_VERSION="${PROJECT_VERSION}")
