# nav::dwa: the dynamic window, samplers, rankings, the controller cycle and the docking
# approach (runtime: plain doubles, no allocation per cycle, no CGAL).
nav_library(dwa
  SOURCES src/sampler.cpp src/controller.cpp src/docking.cpp
  DEPS nav::collision nav::planning nav::geometry)
