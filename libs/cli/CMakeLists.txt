# nav::cli_tool: what every tool's command line shares (exit codes, the guarded boundary where
# exceptions stop, CLI11's parse errors).
nav_library(cli_tool
  SOURCES src/tool.cpp
  DEPS nav::core
  PRIVATE_DEPS CLI11::CLI11)

# nav::cli: the tools' command lines as library functions (apps are thin mains over these).
if(NAV_OFFLINE_TOOLS)
nav_library(cli
  SOURCES src/nav_map.cpp src/nav_map_planning.cpp src/nav_render.cpp
  DEPS nav::core
  PRIVATE_DEPS nav::cli_tool nav::map nav::render nav::map_offline nav::planning nav::geometry
               nav::geometry_exact nav::yamlio nav::run CLI11::CLI11 nlohmann_json::nlohmann_json)
endif()

# nav::cli_run: nav-run's command line, apart so the robot's binary links only runtime
# libraries (no CGAL, no map validation).
nav_library(cli_run
  SOURCES src/nav_run.cpp
  DEPS nav::core
  PRIVATE_DEPS nav::cli_tool nav::run nav::map nav::sim nav::service CLI11::CLI11)

# nav::cli_cmd: nav-cmd, the navigation service's command-line client.
nav_library(cli_cmd
  SOURCES src/nav_cmd.cpp
  DEPS nav::core
  PRIVATE_DEPS nav::cli_tool nav::service nav::geometry CLI11::CLI11 nlohmann_json::nlohmann_json)

# The default drive configuration (config/drives-odrive.yaml), built into nav-run and nav-sim.
file(READ ${PROJECT_SOURCE_DIR}/config/drives-odrive.yaml NAV_DEFAULT_DRIVES_YAML)
configure_file(src/default_drives.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/default_drives.hpp
               @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${PROJECT_SOURCE_DIR}/config/drives-odrive.yaml)
target_include_directories(nav_cli_run PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(nav_cli_run PRIVATE nav::can)

# nav::cli_sim: nav-sim's command line (simulated drives on a real bus, the robot model behind).
nav_library(cli_sim
  SOURCES src/nav_sim.cpp src/sim_sensor_link.cpp
  DEPS nav::core
  PRIVATE_DEPS nav::cli_tool nav::run nav::sim nav::can nav::sensing nav::map CLI11::CLI11)
target_include_directories(nav_cli_sim PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
if(NAV_OFFLINE_TOOLS)
  target_link_libraries(nav_cli_sim PRIVATE nav::map_offline)  # a map YAML as input
endif()
install(FILES ${PROJECT_SOURCE_DIR}/config/drives-odrive.yaml
              ${PROJECT_SOURCE_DIR}/config/drives-cia402.yaml
        DESTINATION ${CMAKE_INSTALL_DATADIR}/tablenav/config)

# nav::cli_bench: nav-bench's command line (timing figures, scaling sweeps).
nav_library(cli_bench
  SOURCES src/nav_bench.cpp src/nav_bench_main.cpp src/nav_bench_report.cpp
  DEPS nav::core nav::collision
  PRIVATE_DEPS nav::cli_tool nav::bench nav::map nav::planning nav::dwa
               nav::geometry CLI11::CLI11 nlohmann_json::nlohmann_json)
# decompose (CGAL references) and scaling (builds bundles): offline only.
if(NAV_OFFLINE_TOOLS)
  target_sources(nav_cli_bench PRIVATE src/nav_bench_scaling.cpp)
  target_link_libraries(nav_cli_bench PRIVATE nav::map_offline nav::geometry_exact)
endif()

# CLI11 2.1 is header-only (no precompiled mode before 2.2): its header costs about 11 s of a
# g++ -O3 compile, half of it parsing. Precompiled once, by nav_cli_tool (tool.cpp includes it
# anyway: a stub would compile CLI11's namespace-scope objects for nothing), for the sources
# that include it; the others skip it.
if(NAV_PCH)
  target_precompile_headers(nav_cli_tool PRIVATE <CLI/CLI.hpp>)
  foreach(t nav_cli nav_cli_run nav_cli_sim nav_cli_bench nav_cli_cmd)
    if(TARGET ${t})
      nav_use_pch(nav_cli_tool ${t})
    endif()
  endforeach()
endif()
set_source_files_properties(src/nav_map_planning.cpp src/nav_bench_report.cpp
  src/nav_bench_scaling.cpp src/sim_sensor_link.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
