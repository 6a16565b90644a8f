find_package(GTest REQUIRED)
include(GoogleTest)

# nav_test(NAME SOURCES... DEPS ...): one GTest program per component, registered with ctest.
function(nav_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(${name} PRIVATE NAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(${name} PRIVATE ${NAV_WARNINGS})
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()

nav_test(test_polygon SOURCES unit/test_polygon.cpp DEPS nav::geometry nav::geometry_exact)
