# nav::dwa: the dynamic window, samplers, rankings and the controller cycle (runtime: plain
# doubles, no allocation per cycle, no CGAL).
nav_library(dwa
  SOURCES src/sampler.cpp src/controller.cpp
  DEPS nav::collision nav::planning nav::geometry)
