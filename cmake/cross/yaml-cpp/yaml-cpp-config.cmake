# yaml-cpp for a cross build (cmake/toolchains/debian-multiarch.cmake says why): the target
# architecture's shared library from libyaml-cpp0.7:ARCH, the headers (in /usr/include, which the cross compiler searches) from the build machine's
# libyaml-cpp-dev (same version, architecture-independent headers). Defines the target yaml-cpp
# as Debian's own yaml-cpp-config.cmake does.
set(_nav_yaml_lib /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libyaml-cpp.so.0.7)
if(NOT EXISTS ${_nav_yaml_lib} OR NOT EXISTS /usr/include/yaml-cpp/yaml.h)
  set(yaml-cpp_FOUND FALSE)
  set(yaml-cpp_NOT_FOUND_MESSAGE
      "needs ${_nav_yaml_lib} (libyaml-cpp0.7:ARCH) and /usr/include/yaml-cpp (libyaml-cpp-dev); "
      "scripts/cross.sh installs both")
  return()
endif()
if(NOT TARGET yaml-cpp)
  add_library(yaml-cpp SHARED IMPORTED)
  set_target_properties(yaml-cpp PROPERTIES IMPORTED_LOCATION ${_nav_yaml_lib}
                        IMPORTED_SONAME libyaml-cpp.so.0.7)
endif()
set(YAML_CPP_LIBRARIES yaml-cpp)
set(yaml-cpp_FOUND TRUE)
set(yaml-cpp_VERSION 0.7.0)
