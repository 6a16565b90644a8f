# nav::yamlio: location-aware YAML reading shared by every input file loader (runtime-safe).
nav_library(yamlio
  SOURCES src/reader.cpp
  DEPS nav::core nav::geometry yaml-cpp)
