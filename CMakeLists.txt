cmake_minimum_required(VERSION 3.25)
project(tablenav VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Dynamic-window navigation toolchain for competition robots")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BUILD_TESTING "Build the test suite" ON)
option(BUILD_BENCHMARKS "Build the Google Benchmark kernels" OFF)
option(NAV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(NAV_LONG_TESTS "Run the randomized tests at their full (opt-in) counts" OFF)
option(NAV_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang only; scripts/fuzz.sh)" OFF)
# OFF: the robot's build (scripts/cross.sh, docs/deployment.md): the runtime only, no CGAL, no
# Cairo. Leaves out nav-map, nav-render, nav::geometry_exact, nav::map_offline, nav::render and
# nav-bench's decompose and scaling subcommands; the tests are then tests/cross.
option(NAV_OFFLINE_TOOLS "Build the offline tools (nav-map, nav-render; CGAL, Cairo)" ON)
# Precompiled headers (cmake/NavTarget.cmake): GoogleTest for the test programs, CLI11 for the
# command-line sources; CI's clean build is CPU-bound on parsing them again in every
# translation unit. Off by default under a compiler launcher (ccache caches no PCH compiles
# without sloppiness settings, so it would lose its hits).
if(CMAKE_CXX_COMPILER_LAUNCHER)
  set(_nav_pch_default OFF)
else()
  set(_nav_pch_default ON)
endif()
option(NAV_PCH "Precompiled headers for the test programs and the CLI11 sources" ${_nav_pch_default})

include(GNUInstallDirs)
include(cmake/NavTarget.cmake)

find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
if(NAV_OFFLINE_TOOLS)
  find_package(CGAL REQUIRED) # offline only: linked by nav::geometry_exact, never by runtime libs
endif()
# 1 or 0: the few runtime sources with an offline-only path (a map YAML as input, nav-bench's
# CGAL subcommands) test it with #if.
add_compile_definitions(NAV_OFFLINE_TOOLS=$<BOOL:${NAV_OFFLINE_TOOLS}>)

# NAV_SANITIZED: the sanitizer runtime is in (either option): slower programs, leak suppressions.
if(NAV_SANITIZE OR NAV_FUZZ)
  set(NAV_SANITIZED_BUILD ON)
  add_compile_definitions(NAV_SANITIZED=1)
endif()
if(NAV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(NAV_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "NAV_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  # Every library is instrumented for coverage and the sanitizers; only the harnesses link the
  # libFuzzer driver (fuzz/CMakeLists.txt). With BUILD_TESTING the same tree is the sanitizer
  # build of the tests (scripts/test.sh): one build for both.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(libs/core)
add_subdirectory(libs/geometry)
add_subdirectory(libs/yamlio)
add_subdirectory(libs/map)
add_subdirectory(libs/planning)
add_subdirectory(libs/trajectory)
add_subdirectory(libs/collision)
add_subdirectory(libs/estimate)
add_subdirectory(libs/dwa)
if(NAV_OFFLINE_TOOLS)
  add_subdirectory(libs/render)
endif()
add_subdirectory(libs/bench)
add_subdirectory(libs/drive)
add_subdirectory(libs/can)
add_subdirectory(libs/sensing)
add_subdirectory(libs/sim)
add_subdirectory(libs/run)
add_subdirectory(libs/service)
add_subdirectory(libs/cli)
if(NAV_OFFLINE_TOOLS)
  add_subdirectory(apps/nav-map)
endif()
add_subdirectory(apps/nav-run)
add_subdirectory(apps/nav-sim)
add_subdirectory(apps/nav-cmd)
if(NAV_OFFLINE_TOOLS)
  add_subdirectory(apps/nav-render)
endif()
add_subdirectory(apps/nav-bench)

if(BUILD_TESTING)
  enable_testing()
  if(NAV_OFFLINE_TOOLS)
    add_subdirectory(tests)
  else()
    add_subdirectory(tests/cross)  # the runtime's tests, under QEMU when cross-compiled
  endif()
endif()
if(BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(NAV_FUZZ)
  add_subdirectory(fuzz)
endif()

# Installed package: find_package(tablenav) gives the nav:: targets.
include(CMakePackageConfigHelpers)
install(EXPORT tablenavTargets NAMESPACE nav:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tablenav)
configure_package_config_file(cmake/tablenavConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/tablenavConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tablenav)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/tablenavConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tablenavConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/tablenavConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tablenav)

# Debian packages (tablenav-runtime, tablenav-tools) and the systemd unit: docs/deployment.md.
include(cmake/Packaging.cmake)
