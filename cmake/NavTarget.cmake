# nav_library(NAME SOURCES... [DEPS ...] [PRIVATE_DEPS ...])
# One library per concept area: target nav_<name>, alias nav::<name>, headers in
# libs/<name>/include, installed and exported.
# -Wno-restrict: g++ 12 at -O3 reports false -Wrestrict overlaps inside std::string's operator+
# (GCC bug 105651, fixed in 13); the warning is silenced, nothing in our code relies on it.
# clang (the fuzz build) has no -Wrestrict.
set(NAV_WARNINGS -Wall -Wextra -Werror -Wshadow -Wconversion -Wno-sign-conversion)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND NAV_WARNINGS -Wno-restrict)
endif()

function(nav_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  set(target nav_${name})
  if(ARG_SOURCES)
    add_library(${target} STATIC ${ARG_SOURCES})
    target_include_directories(${target} PUBLIC
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(${target} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
    target_compile_options(${target} PRIVATE ${NAV_WARNINGS})
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  else()
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(${target} INTERFACE ${ARG_DEPS})
  endif()
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  add_library(nav::${name} ALIAS ${target})
  install(TARGETS ${target} EXPORT tablenavTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/include)
    install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endfunction()

# nav_app(NAME SOURCES... DEPS ...)
function(nav_app name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  target_compile_options(${name} PRIVATE ${NAV_WARNINGS})
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

# nav_pch_target(NAME PIC HEADERS...): an object library holding only the precompiled headers
# HEADERS (NAV_PCH), for nav_use_pch to share: one PCH compile instead of one per target. PIC
# (ON or OFF) must match the targets that reuse it (-fPIC is part of a PCH's validity: the
# libraries are PIC, the test programs not). Linking the libraries in the remaining arguments'
# LINK list gives their include directories and definitions.
function(nav_pch_target name pic)
  cmake_parse_arguments(ARG "" "" "HEADERS;LINK" ${ARGN})
  if(NOT NAV_PCH)
    return()
  endif()
  set(stub ${CMAKE_CURRENT_BINARY_DIR}/${name}_stub.cpp)
  if(NOT EXISTS ${stub})
    file(WRITE ${stub} "// The object library ${name} exists for its precompiled headers.\n")
  endif()
  # The stub sees the headers too (CMake makes no PCH for a target none of whose sources use
  # it): cheap for headers without namespace-scope objects to compile, such as GoogleTest's.
  add_library(${name} OBJECT ${stub})
  target_link_libraries(${name} PRIVATE ${ARG_LINK})
  target_compile_options(${name} PRIVATE ${NAV_WARNINGS})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ${pic})
  target_precompile_headers(${name} PRIVATE ${ARG_HEADERS})
endfunction()

# nav_use_pch(PCH_TARGET TARGETS...): TARGETS reuse PCH_TARGET's precompiled headers (when
# NAV_PCH). Their sources get the headers force-included: a source that does not use them
# would pay for more than it saves (CLI11's namespace-scope objects are compiled in every
# translation unit that sees the header), so mark such sources SKIP_PRECOMPILE_HEADERS.
function(nav_use_pch pch)
  if(NOT NAV_PCH)
    return()
  endif()
  foreach(t ${ARGN})
    target_precompile_headers(${t} REUSE_FROM ${pch})
  endforeach()
endfunction()

# The GoogleTest header and the standard headers most test programs share, precompiled once for
# every test program (tests/, tests/cross/): parsing them is about a fifth of a test program's
# compile.
set(NAV_TEST_PCH_HEADERS <gtest/gtest.h> <algorithm> <array> <chrono> <cmath> <cstdio> <cstdlib>
    <cstring> <filesystem> <fstream> <functional> <map> <memory> <numbers> <random> <sstream>
    <string> <vector>)
