find_package(GTest REQUIRED)
include(GoogleTest)
nav_pch_target(nav_test_pch OFF HEADERS ${NAV_TEST_PCH_HEADERS} LINK GTest::gtest)

# nav_test(NAME SOURCES... DEPS ...): one GTest program per component, registered with ctest.
function(nav_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(${name} PRIVATE NAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(${name} PRIVATE ${NAV_WARNINGS})
  nav_use_pch(nav_test_pch ${name})
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()

nav_test(test_core SOURCES unit/test_core.cpp DEPS nav::core)
nav_test(test_polygon SOURCES unit/test_polygon.cpp DEPS nav::geometry nav::geometry_exact)
nav_test(test_parse SOURCES unit/test_parse.cpp DEPS nav::geometry)
# The tool boundary (libs/cli/src/tool.hpp, private to the CLI): exit codes, guarded().
nav_test(test_cli_tool SOURCES unit/test_cli_tool.cpp DEPS nav::cli_tool)
target_include_directories(test_cli_tool PRIVATE ${PROJECT_SOURCE_DIR}/libs/cli/src)
target_link_libraries(test_cli_tool PRIVATE CLI11::CLI11)
nav_test(test_expansion SOURCES unit/test_expansion.cpp DEPS nav::geometry)
nav_test(test_map_load SOURCES unit/test_map_load.cpp DEPS nav::map_offline)
nav_test(test_cli_golden SOURCES cli/golden_test.cpp DEPS nav::cli nav::cli_bench yaml-cpp)

# The real binary, for the process exit codes the contract promises.
add_test(NAME nav_map_binary_bad_input_exits_2
  COMMAND sh -c "$<TARGET_FILE:nav-map> check tests/fixtures/bad/empty.yaml; test $? -eq 2"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME nav_map_binary_good_map_exits_0
  COMMAND $<TARGET_FILE:nav-map> check maps/eurobot.yaml WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# find_package(tablenav) from an installed tree (not in the sanitizer build: the consumer
# would need the sanitizer runtime too).
if(NOT NAV_SANITIZED_BUILD)
  add_test(NAME package_find_package_consumer
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(package_find_package_consumer PROPERTIES TIMEOUT 300)
endif()
nav_test(test_bundle SOURCES unit/test_bundle.cpp DEPS nav::map_offline nlohmann_json::nlohmann_json)
add_test(NAME nav_map_binary_builds_every_bundled_map
  COMMAND sh -c "for m in maps/*.yaml; do $<TARGET_FILE:nav-map> build $m -o ${CMAKE_CURRENT_BINARY_DIR}/bundles/$(basename $m .yaml) || exit 1; done"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
nav_test(test_decompose SOURCES unit/test_decompose.cpp DEPS nav::geometry nav::geometry_exact)
nav_test(test_planning SOURCES unit/test_planning.cpp DEPS nav::planning)
nav_test(test_collision SOURCES unit/test_collision.cpp
  DEPS nav::collision nav::dwa nav::map_offline nav::geometry_exact)
nav_test(test_planning_bundle SOURCES unit/test_planning_bundle.cpp
  DEPS nav::planning nav::map_offline nav::cli nlohmann_json::nlohmann_json)
nav_test(test_dwa SOURCES unit/test_dwa.cpp DEPS nav::dwa nav::map_offline)
nav_test(test_can_codecs SOURCES unit/test_can_codecs.cpp DEPS nav::can)
nav_test(test_can_backends SOURCES unit/test_can_backends.cpp DEPS nav::can)
nav_test(test_can_drives SOURCES unit/test_can_drives.cpp DEPS nav::can)
nav_test(test_can_loop SOURCES unit/test_can_loop.cpp DEPS nav::can)
nav_test(test_can_sim_drives SOURCES unit/test_can_sim_drives.cpp DEPS nav::can)
nav_test(test_can_conformance SOURCES unit/test_can_conformance.cpp DEPS nav::can)
nav_test(test_render SOURCES unit/test_render.cpp
  DEPS nav::render nav::cli nav::map_offline nav::planning nav::collision nav::dwa
       PkgConfig::CAIRO)
# Same picture, same bytes across processes too; and the real binary's exit code for bad usage.
add_test(NAME nav_render_binary_is_deterministic
  COMMAND sh -c "set -e; d=${CMAKE_CURRENT_BINARY_DIR}/render-determinism; rm -rf $d; mkdir -p $d; $<TARGET_FILE:nav-map> build maps/eurobot.yaml -o $d/bundle >/dev/null; for f in svg png; do $<TARGET_FILE:nav-render> $d/bundle -o $d/a.$f --layers all >/dev/null; $<TARGET_FILE:nav-render> $d/bundle -o $d/b.$f --layers all >/dev/null; cmp $d/a.$f $d/b.$f; done; rc=0; $<TARGET_FILE:nav-render> $d/bundle -o $d/c.jpg 2>/dev/null || rc=$?; test $rc -eq 2"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# nav-run as a library call: validation first, and zero commanded after a failure on a real bus.
nav_test(test_cli_run SOURCES unit/test_cli_run.cpp DEPS nav::cli nav::cli_run nav::can)
# The closed-loop scenario suite (nav-run --bus sim on the bundled maps, independent contact check).
nav_test(test_scenarios SOURCES scenarios/scenario_test.cpp
  DEPS nav::cli nav::cli_run nav::trajectory nav::map_offline nav::geometry_exact yaml-cpp)
# nav-run against nav-sim as processes (UDP on 127.0.0.1, SLCAN over a pty): real time, so run
# alone (RUN_SERIAL) to keep a busy machine from starving the two processes.
nav_test(test_can_e2e SOURCES unit/test_can_e2e.cpp DEPS nav::can nav::trajectory nav::map_offline
         nav::geometry_exact)
target_compile_definitions(test_can_e2e PRIVATE NAV_RUN_BIN="$<TARGET_FILE:nav-run>"
  NAV_SIM_BIN="$<TARGET_FILE:nav-sim>" NAV_MAP_BIN="$<TARGET_FILE:nav-map>")
add_dependencies(test_can_e2e nav-run nav-sim nav-map)
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
  ${CMAKE_CURRENT_BINARY_DIR}/test_can_e2e_properties.cmake)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/test_can_e2e_properties.cmake
  "foreach(t \${test_can_e2e_TESTS})\n  set_tests_properties(\${t} PROPERTIES RUN_SERIAL TRUE TIMEOUT 180)\nendforeach()\n")

# nav-bench: the helpers (percentiles, the Dijkstra NF reference), then every subcommand on a
# bundled map with two iterations: its --json document validated against docs/nav-bench.schema.json
# (python3-jsonschema, a Debian package: a real JSON Schema implementation, not a hand-written
# subset), the scaling CSV headers and PNGs, and the binary's exit code for bad usage.
nav_test(test_bench SOURCES unit/test_bench.cpp DEPS nav::bench nav::planning PkgConfig::CAIRO)
find_program(NAV_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(NAV_PYTHON3 python3)
foreach(b collision samplers cycle graph nf decompose)
  add_test(NAME nav_bench_${b}_json_validates
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/nav_bench_json.sh $<TARGET_FILE:nav-bench>
            ${NAV_PYTHON3} ${b} maps/eurobot.yaml ${CMAKE_CURRENT_BINARY_DIR}/nav-bench-json
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endforeach()
# A bundle directory as input, too (what the robot computer has).
add_test(NAME nav_bench_on_a_bundle_dir_json_validates
  COMMAND sh -c "set -e; d=${CMAKE_CURRENT_BINARY_DIR}/nav-bench-bundle; rm -rf $d; mkdir -p $d; $<TARGET_FILE:nav-map> build maps/paper-fig5.yaml -o $d/bundle >/dev/null; sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/nav_bench_json.sh $<TARGET_FILE:nav-bench> ${NAV_PYTHON3} cycle $d/bundle $d"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME nav_bench_scaling_quick_writes_csv_and_png
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/nav_bench_scaling.sh $<TARGET_FILE:nav-bench>
          ${CMAKE_CURRENT_BINARY_DIR}/nav-bench-scaling
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME nav_bench_binary_bad_usage_exits_2
  COMMAND sh -c "rc=0; $<TARGET_FILE:nav-bench> collision maps/eurobot.yaml --iterations x 2>/dev/null || rc=$?; test $rc -eq 2 || exit 1; rc=0; $<TARGET_FILE:nav-bench> nosuch 2>/dev/null || rc=$?; test $rc -eq 2"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# The soak (docs/testing.md): seeded closed-loop runs on the bundled maps and random tables,
# noise and latency on, an opponent on half of them; scripts/soak.sh runs the full 1,000.
# ctest runs a short version.
add_executable(nav-soak soak/nav_soak.cpp)
target_link_libraries(nav-soak PRIVATE nav::run nav::map_offline nav::planning nav::geometry_exact)
target_include_directories(nav-soak PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(nav-soak PRIVATE NAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(nav-soak PRIVATE ${NAV_WARNINGS})
# 40 runs (a few seconds); 10 under the sanitizers, which run it about ten times slower.
if(NAV_SANITIZED_BUILD)
  set(NAV_SOAK_SHORT_RUNS 10)
else()
  set(NAV_SOAK_SHORT_RUNS 40)
endif()
# The soak as it stood before the match's sensors (dead reckoning, opponents seen as they are,
# 40 mm margin): contact-free. With sensing on (nav-soak's default) it is not yet
# (docs/testing.md).
add_test(NAME soak_short COMMAND nav-soak --runs ${NAV_SOAK_SHORT_RUNS} --seed 1 --tables 4
  --no-sensing --margin-mm 40 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(soak_short PROPERTIES TIMEOUT 300)
# The docking soak (docs/docking.md, docs/testing.md): goal poses 5-80 mm from the nearest
# obstacle, ideal and noisy robot; ctest runs a short version of each.
add_executable(nav-dock-soak soak/nav_dock_soak.cpp)
target_link_libraries(nav-dock-soak PRIVATE nav::run nav::map_offline nav::planning
  nav::geometry_exact)
target_include_directories(nav-dock-soak PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(nav-dock-soak PRIVATE NAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(nav-dock-soak PRIVATE ${NAV_WARNINGS})
if(NAV_SANITIZED_BUILD)
  set(NAV_DOCK_SOAK_SHORT_RUNS 6)
else()
  set(NAV_DOCK_SOAK_SHORT_RUNS 30)
endif()
# A refused goal (no approach) is an explained miss; in 30 runs one is 3 %, so the short
# versions hold to 90 % and to no contact and nothing unexplained; the full runs (400 each,
# scripts/dock-soak.sh) to 98 % ideal and 95 % noisy. The noisy one with localisation: dead
# reckoning alone drifts up to 27 mm over the soak's paths, more than the margin (docs/docking.md).
add_test(NAME dock_soak_short COMMAND nav-dock-soak --runs ${NAV_DOCK_SOAK_SHORT_RUNS} --seed 1
  --tables 2 --min-reached-pct 90 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME dock_soak_short_sensing COMMAND nav-dock-soak --runs ${NAV_DOCK_SOAK_SHORT_RUNS}
  --seed 2 --tables 2 --sensing --min-reached-pct 90 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# With an opponent that gives way on every other run (--opponents).
add_test(NAME dock_soak_short_opponents COMMAND nav-dock-soak --runs ${NAV_DOCK_SOAK_SHORT_RUNS}
  --seed 3 --tables 2 --opponents --min-reached-pct 90 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(dock_soak_short dock_soak_short_sensing dock_soak_short_opponents
  PROPERTIES TIMEOUT 300)
# Fault injection on the bus (FaultyBus), nav-run's loop against simulated ODrive axes in
# simulated time (docs/testing.md).
nav_test(test_can_faults SOURCES unit/test_can_faults.cpp
  DEPS nav::run nav::can nav::sim nav::map_offline nav::planning nav::geometry_exact)
# Inputs the fuzzers found (fuzz/, docs/testing.md), as plain regression tests.
nav_test(test_fuzz_regressions SOURCES unit/test_fuzz_regressions.cpp
  DEPS nav::planning nav::map_offline nav::cli nav::can)

# The run loop's parts and the loop's allocation-free cycles; the simulated robot.
nav_test(test_run SOURCES unit/test_run.cpp unit/test_run_feasibility.cpp DEPS nav::run nav::map_offline nav::geometry_exact)
nav_test(test_sim SOURCES unit/test_sim.cpp DEPS nav::sim)
# The navigation service: codec, link, the loop in service mode under a scripted strategy.
nav_test(test_service SOURCES unit/test_service.cpp DEPS nav::service nav::run nav::map_offline
         nav::planning nav::trajectory)
# ... and end to end: nav-run --serve as a process, a strategy over a Unix socket, a 100 s match
# at 5x real time on both sides, the independent contact check on the log.
nav_test(test_service_e2e SOURCES unit/test_service_e2e.cpp DEPS nav::service nav::trajectory
         nav::map_offline nav::geometry_exact nlohmann_json::nlohmann_json)
target_compile_definitions(test_service_e2e PRIVATE NAV_RUN_BIN="$<TARGET_FILE:nav-run>"
  NAV_MAP_BIN="$<TARGET_FILE:nav-map>")
add_dependencies(test_service_e2e nav-run nav-map)
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
  ${CMAKE_CURRENT_BINARY_DIR}/test_service_e2e_properties.cmake)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/test_service_e2e_properties.cmake
  "foreach(t \${test_service_e2e_TESTS})\n  set_tests_properties(\${t} PROPERTIES RUN_SERIAL TRUE TIMEOUT 240)\nendforeach()\n")
# docs/service.md's Python strategy against nav-run --serve --bus sim, every line against
# docs/service.schema.json (python3-jsonschema), and the docs' copy of the example.
add_test(NAME service_strategy_example
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/service/strategy_example.sh $<TARGET_FILE:nav-map>
          $<TARGET_FILE:nav-run> $<TARGET_FILE:nav-cmd> ${NAV_PYTHON3} ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/service-strategy-example)
set_tests_properties(service_strategy_example PROPERTIES RUN_SERIAL TRUE TIMEOUT 180)
# python-can (Debian's python3-can) as the other end of nav-sim and nav-run (tests/interop,
# docs/can.md): its slcan bus as the host and as the drives, its log reader and writer, a
# CANopen exchange. Skipped (exit 77) only where python3-can is missing; real time, so alone.
foreach(t slcan_host_vs_nav_sim drives_and_logs_vs_nav_run canopen_vs_nav_sim)
  add_test(NAME interop_${t}
    COMMAND ${NAV_PYTHON3} -B ${CMAKE_CURRENT_SOURCE_DIR}/interop/${t}.py
            --nav-run $<TARGET_FILE:nav-run> --nav-sim $<TARGET_FILE:nav-sim>
            --nav-map $<TARGET_FILE:nav-map> --work ${CMAKE_CURRENT_BINARY_DIR}/interop/${t}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(interop_${t} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180 RUN_SERIAL TRUE)
endforeach()
# The Debian packages (cmake/Packaging.cmake): cpack, their Depends, tablenav-runtime unpacked
# into a scratch root running nav-run --help and a simulated run (tests/cross/deb_test.sh; the
# cross builds run it too). Not under the sanitizers: the packages are Release builds.
if(NOT NAV_SANITIZED_BUILD)
  add_test(NAME package_deb
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cross/deb_test.sh ${PROJECT_BINARY_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/deb $<TARGET_FILE:nav-map> ""
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(package_deb PROPERTIES TIMEOUT 900)  # dpkg-shlibdeps is slow on a busy machine
endif()
nav_test(test_estimate SOURCES unit/test_estimate.cpp DEPS nav::estimate)
nav_test(test_tracker SOURCES unit/test_tracker.cpp DEPS nav::estimate)
nav_test(test_sensing SOURCES unit/test_sensing.cpp DEPS nav::sensing)
nav_test(test_sim_sensors SOURCES unit/test_sim_sensors.cpp DEPS nav::sensing)
nav_test(test_moving_discs SOURCES unit/test_moving_discs.cpp DEPS nav::collision)

# The slowest tests start first (ctest -j runs in descending COST): on a clean checkout ctest has
# no timings of its own yet (Testing/Temporary/CTestCostData.txt), and a 45 s test started last
# would leave the other core idle. Seconds as measured, the larger of Release and sanitizers.
set(NAV_TEST_COSTS
  test_decompose "Decompose.RandomPolygonsAgainstReferences" 50
  test_collision "CollisionRandom.AgreesWithDenseSamplingReference" 45
  test_collision "CollisionRandom.ReferenceShortcutsAgreeWithPlainDenseSampling" 5
  test_scenarios "Scenarios.EveryRunEndsAsExpectedWithoutContact" 12
  test_planning "NavFunction.MatchesExactGeodesicsOnRandomTables" 5
  test_expansion "Expansion.CircumscribedPolygonOvershoot" 3.5
  test_moving_discs "MovingDiscs.ConservativeAgainstDenseSampling" 2.5
  test_dwa "Controller.FastPathsRankLikeThePlainArithmetic" 2.5)
set(costs_file ${CMAKE_CURRENT_BINARY_DIR}/test_costs.cmake)
set(costs "")
while(NAV_TEST_COSTS)
  list(POP_FRONT NAV_TEST_COSTS program test cost)
  # list(FIND), not if(IN_LIST): ctest reads the file with no policies set.
  string(APPEND costs "list(FIND ${program}_TESTS \"${test}\" i)\nif(NOT i EQUAL -1)\n"
         "  set_tests_properties(\"${test}\" PROPERTIES COST ${cost})\nendif()\n")
endwhile()
file(WRITE ${costs_file} "${costs}")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${costs_file})
set_tests_properties(soak_short PROPERTIES COST 5)
if(NOT NAV_SANITIZED_BUILD)
  set_tests_properties(package_deb PROPERTIES COST 7)
  set_tests_properties(package_find_package_consumer PROPERTIES COST 3)
endif()
