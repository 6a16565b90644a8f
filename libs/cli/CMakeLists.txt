# nav::cli: the tools' command lines as library functions (apps are thin mains over these).
nav_library(cli
  SOURCES src/nav_map.cpp src/nav_map_planning.cpp src/nav_render.cpp
  DEPS nav::core
  PRIVATE_DEPS nav::map nav::render nav::map_offline nav::planning nav::geometry nav::geometry_exact CLI11::CLI11 nlohmann_json::nlohmann_json)

# nav::cli_run: nav-run's command line, apart so the robot's binary links only runtime
# libraries (no CGAL, no map validation).
nav_library(cli_run
  SOURCES src/nav_run.cpp
  DEPS nav::core
  PRIVATE_DEPS nav::run nav::map nav::sim CLI11::CLI11)
