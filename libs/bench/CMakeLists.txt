# nav::bench: what the Google Benchmark programs (benchmarks/) and nav-bench share: the machine
# description, CPU-time measurement with percentiles, seeded fixtures (collision queries, cycle
# states, random tables), the 8-connected Dijkstra NF reference and log-log plots (Cairo, private).
nav_library(bench
  SOURCES src/machine.cpp src/measure.cpp src/fixtures.cpp src/nf_reference.cpp src/plot.cpp
  DEPS nav::map nav::collision nav::dwa nav::planning nav::geometry nav::core)
# Map YAML input, in-memory bundle building and the plots: offline only (CGAL, Cairo).
if(NAV_OFFLINE_TOOLS)
  target_link_libraries(nav_bench PRIVATE nav::map_offline PkgConfig::CAIRO)
endif()
