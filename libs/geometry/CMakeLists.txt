# nav::geometry: plain double geometry the runtime uses (no CGAL anywhere in it).
nav_library(geometry
  SOURCES src/polygon.cpp
          src/expansion.cpp
          src/parse.cpp
  DEPS nav::core)

if(NOT NAV_OFFLINE_TOOLS)
  return()  # the robot's build: no CGAL
endif()

# nav::geometry_exact: the offline half (map validation, decomposition, oracles). CGAL stays in
# its .cpp files, never in its headers, and the runtime libraries do not link it.
nav_library(geometry_exact
  SOURCES src/exact_predicates.cpp
  DEPS nav::geometry
  PRIVATE_DEPS CGAL::CGAL)
# Convex decomposition (Keil-Snoeyink, exact) and its checker; CGAL only in decompose_cgal.cpp.
target_sources(nav_geometry_exact PRIVATE src/decompose.cpp src/keil_snoeyink.cpp
               src/partition_check.cpp src/decompose_cgal.cpp)
