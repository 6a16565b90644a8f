# nav::cli: the tools' command lines as library functions (apps are thin mains over these).
nav_library(cli
  SOURCES src/nav_map.cpp src/nav_map_planning.cpp src/nav_render.cpp
  DEPS nav::core
  PRIVATE_DEPS nav::map nav::render nav::map_offline nav::planning nav::geometry nav::geometry_exact CLI11::CLI11 nlohmann_json::nlohmann_json)
