# The runtime's tests for a NAV_OFFLINE_TOOLS=OFF build (the robot's: scripts/cross.sh), run by
# ctest under qemu-user when cross-compiled (CMAKE_CROSSCOMPILING_EMULATOR, set by
# cmake/toolchains/*.cmake). Bundles come from the build machine's nav-map, as on a real robot:
# NAV_HOST_BUILD_DIR is a native build directory (with offline tools) holding nav-map and nav-run.
# Chosen for cost (docs/deployment.md): the runtime components' unit tests that need no map
# YAML, one simulated Eurobot run, the native/emulated first-cycles comparison with both
# rankings, the nav-run <-> nav-sim UDP loop, nav-bench's and nav-sim's runtime-only behaviour
# and the Debian package.
find_package(GTest REQUIRED)
nav_pch_target(nav_test_pch OFF HEADERS ${NAV_TEST_PCH_HEADERS} LINK GTest::gtest)

set(NAV_HOST_BUILD_DIR "" CACHE PATH
    "native build directory (NAV_OFFLINE_TOOLS=ON) with apps/nav-map/nav-map, apps/nav-run/nav-run")
set(host_nav_map ${NAV_HOST_BUILD_DIR}/apps/nav-map/nav-map)
set(host_nav_run ${NAV_HOST_BUILD_DIR}/apps/nav-run/nav-run)
if(NOT NAV_HOST_BUILD_DIR OR NOT EXISTS ${host_nav_map} OR NOT EXISTS ${host_nav_run})
  message(FATAL_ERROR "tests/cross: NAV_HOST_BUILD_DIR='${NAV_HOST_BUILD_DIR}' must be a native "
                      "build directory with nav-map and nav-run built (scripts/cross.sh makes one); "
                      "or configure with -DBUILD_TESTING=OFF")
endif()
# For the shell scripts: the emulator as one word list ("" natively).
string(JOIN " " emu ${CMAKE_CROSSCOMPILING_EMULATOR})
set(src ${CMAKE_CURRENT_SOURCE_DIR})
set(out ${CMAKE_CURRENT_BINARY_DIR})
set(bundle ${out}/bundles/eurobot)

# Unit tests of the runtime components (sources in tests/unit), one ctest test per program:
# each qemu start costs ~0.1 s, so not one per test case. Left out: the two randomized
# oracle comparisons that take 2-3 s natively and over two minutes each under qemu (plain
# double arithmetic, run by the native suite); their suites' other cases run.
set(gtest_filter_test_expansion --gtest_filter=-Expansion.CircumscribedPolygonOvershoot)
set(gtest_filter_test_planning --gtest_filter=-NavFunction.MatchesExactGeodesicsOnRandomTables)
# By default (CI: scripts/test.sh) the byte-level ones, where the architecture could show:
# frame codecs (little-endian fields, floats), the bus back-ends (SLCAN, cannelloni, candump),
# the drive protocols and the simulated robot. NAV_CROSS_ALL_UNIT_TESTS=ON adds the geometry, planning and loop
# programs (compiling them costs about a fifth of the cross build; the first-cycles comparison
# below exercises the same code end to end).
option(NAV_CROSS_ALL_UNIT_TESTS "tests/cross: every runtime unit test program, not only the byte-level ones" OFF)
set(cross_unit_tests test_can_codecs test_can_backends test_can_drives test_sim)
if(NAV_CROSS_ALL_UNIT_TESTS)
  list(APPEND cross_unit_tests test_expansion test_planning test_can_loop test_can_sim_drives)
endif()
foreach(t ${cross_unit_tests})
  add_executable(${t} ${PROJECT_SOURCE_DIR}/tests/unit/${t}.cpp)
  target_link_libraries(${t} PRIVATE GTest::gtest GTest::gtest_main)
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(${t} PRIVATE NAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(${t} PRIVATE ${NAV_WARNINGS})
  nav_use_pch(nav_test_pch ${t})
  add_test(NAME cross_${t} COMMAND ${t} --gtest_brief=1 ${gtest_filter_${t}}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(cross_${t} PROPERTIES TIMEOUT 300)
endforeach()
foreach(t ${cross_unit_tests})
  if(t STREQUAL test_expansion)
    target_link_libraries(${t} PRIVATE nav::geometry)
  elseif(t STREQUAL test_planning)
    target_link_libraries(${t} PRIVATE nav::planning)
  elseif(t STREQUAL test_sim)
    target_link_libraries(${t} PRIVATE nav::sim)
  else()
    target_link_libraries(${t} PRIVATE nav::can)
  endif()
endforeach()

# The bundle, made on the build machine (x86-64) as on the team's laptop.
add_test(NAME cross_bundle_eurobot
  COMMAND sh -c "rm -rf ${bundle} && ${host_nav_map} build maps/eurobot.yaml -o ${bundle} >/dev/null"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cross_bundle_eurobot PROPERTIES FIXTURES_SETUP cross_bundle)

# A simulated Eurobot run on the target: the bundle loads (byte order, .npy dtype, alignment,
# SHA-256) and the robot reaches the goal.
add_test(NAME cross_sim_run_eurobot
  COMMAND nav-run ${bundle} --start 400,500,0 --goal target --bus sim --ranking gdwa-rhc)
set_tests_properties(cross_sim_run_eurobot PROPERTIES FIXTURES_REQUIRED cross_bundle
  TIMEOUT 300)  # exit 0: goal reached

# The same decisions as on the build machine: the native and the emulated nav-run, same bundle
# and seed, must log the same first cycles (poses, wheel speeds, commands, status).
foreach(r dwa gdwa-rhc)
  add_test(NAME cross_same_first_cycles_${r}
    COMMAND sh ${src}/same_decisions.sh "${emu}" $<TARGET_FILE:nav-run> ${host_nav_run} ${bundle}
            ${out}/same-${r} 100 --ranking ${r} --sampling stochastic-radial --seed 7
            --start 400,500,0 --goal target
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(cross_same_first_cycles_${r} PROPERTIES FIXTURES_REQUIRED cross_bundle
    TIMEOUT 300)
endforeach()

# nav-run <-> nav-sim over UDP (cannelloni) on 127.0.0.1, both emulated, in real time: alone.
add_test(NAME cross_udp_loop
  COMMAND sh ${src}/udp_loop.sh "${emu}" $<TARGET_FILE:nav-run> $<TARGET_FILE:nav-sim> ${bundle}
          ${out}/udp-loop
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cross_udp_loop PROPERTIES FIXTURES_REQUIRED cross_bundle RUN_SERIAL TRUE
  TIMEOUT 180)

# nav-bench on the target: a bundle works, the CGAL subcommands say they are not in this build.
add_test(NAME cross_nav_bench_cycle
  COMMAND nav-bench cycle ${bundle} --iterations 3 --warmup 1 -q --resolution 11)
set_tests_properties(cross_nav_bench_cycle PROPERTIES FIXTURES_REQUIRED cross_bundle
  PASS_REGULAR_EXPRESSION "median")
foreach(b decompose scaling)
  add_test(NAME cross_nav_bench_${b}_not_built COMMAND nav-bench ${b} ${bundle})
  set_tests_properties(cross_nav_bench_${b}_not_built PROPERTIES
    PASS_REGULAR_EXPRESSION "'${b}' is not in this runtime-only build")
endforeach()
add_test(NAME cross_nav_sim_map_yaml_needs_a_bundle
  COMMAND nav-sim maps/eurobot.yaml --bus udp:127.0.0.1:1:2 --start start
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cross_nav_sim_map_yaml_needs_a_bundle PROPERTIES
  PASS_REGULAR_EXPRESSION "reads bundle directories only")

# The Debian package: built, its Depends, unpacked into a scratch root and run from there.
add_test(NAME cross_package_deb
  COMMAND bash ${src}/deb_test.sh ${PROJECT_BINARY_DIR} ${out}/deb ${host_nav_map} "${emu}"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cross_package_deb PROPERTIES TIMEOUT 900)  # dpkg-shlibdeps: slow when busy

# Resident memory of a simulated run on the target under its 64 MB budget (docs/deployment.md).
# Under qemu-user the figure includes the emulator and its translated code (about 23 MB for
# nav-run --help alone), so it bounds nav-run's own from above.
add_test(NAME cross_nav_run_rss_under_64mb
  COMMAND sh -c "/usr/bin/time -f '%M' -o ${out}/rss.txt ${emu} $<TARGET_FILE:nav-run> ${bundle} --start 400,500,0 --goal target --bus sim --ranking dwa >/dev/null && kb=$(cat ${out}/rss.txt) && echo \"max resident set $kb kB\" && test $kb -lt 65536")
set_tests_properties(cross_nav_run_rss_under_64mb PROPERTIES FIXTURES_REQUIRED cross_bundle
  TIMEOUT 300)
