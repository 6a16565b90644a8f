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

include(GNUInstallDirs)
include(cmake/NavTarget.cmake)

find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CGAL REQUIRED)   # offline only: linked by nav::geometry_exact, never by runtime libs

if(NAV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(NAV_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "NAV_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  # Every library is instrumented for coverage and the sanitizers; only the harnesses link the
  # libFuzzer driver (fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(libs/core)
add_subdirectory(libs/geometry)
add_subdirectory(libs/yamlio)
add_subdirectory(libs/map)
add_subdirectory(libs/planning)
add_subdirectory(libs/collision)
add_subdirectory(libs/estimate)
add_subdirectory(libs/dwa)
add_subdirectory(libs/render)
add_subdirectory(libs/bench)
add_subdirectory(libs/can)
add_subdirectory(libs/sensing)
add_subdirectory(libs/sim)
add_subdirectory(libs/run)
add_subdirectory(libs/cli)
add_subdirectory(apps/nav-map)
add_subdirectory(apps/nav-run)
add_subdirectory(apps/nav-sim)
add_subdirectory(apps/nav-render)
add_subdirectory(apps/nav-bench)

if(BUILD_TESTING)
  enable_testing()
  add_subdirectory(tests)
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
