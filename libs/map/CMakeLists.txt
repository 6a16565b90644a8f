# nav::map: the map model, YAML loading and validation (uses exact predicates from
# nav::geometry_exact privately) and, later, the artefact bundle.
nav_library(map
  SOURCES src/map.cpp src/load.cpp
  DEPS nav::geometry nav::core
  PRIVATE_DEPS nav::geometry_exact yaml-cpp)
