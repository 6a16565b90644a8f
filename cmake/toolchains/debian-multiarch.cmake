# What the Debian cross toolchain files share (included by aarch64-linux-gnu.cmake and
# arm-linux-gnueabihf.cmake, which set NAV_CROSS_TRIPLE, NAV_CROSS_DEB_ARCH, NAV_CROSS_QEMU).
# Debian multiarch needs no sysroot: the target's libraries are in /usr/lib/TRIPLE, its headers
# in /usr/include (and /usr/include/TRIPLE), and the cross compiler searches both by itself.
set(CMAKE_C_COMPILER ${NAV_CROSS_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${NAV_CROSS_TRIPLE}-g++)
set(CMAKE_LIBRARY_ARCHITECTURE ${NAV_CROSS_TRIPLE})

# Programs (protoc-like generators, python3 for the tests) are the build machine's; libraries
# and CMake packages only the target's: never link an x86-64 library by mistake.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/${NAV_CROSS_TRIPLE}/pkgconfig:/usr/share/pkgconfig)

# yaml-cpp: Debian bookworm's libyaml-cpp-dev is not co-installable across architectures (it
# would replace the build machine's), so only the target's runtime library libyaml-cpp0.7:ARCH
# is installed and this package file points at it, with the (identical) headers of the build
# machine's libyaml-cpp-dev. scripts/cross.sh checks the two versions are the same.
set(yaml-cpp_DIR ${CMAKE_CURRENT_LIST_DIR}/../cross/yaml-cpp CACHE PATH
    "yaml-cpp for the target (cmake/cross/yaml-cpp)")

# ctest and the tests run the target's programs under qemu-user; -L: the target's dynamic
# loader and C library from libc6-ARCH-cross (no binfmt_misc registration needed).
find_program(NAV_CROSS_QEMU_PROGRAM ${NAV_CROSS_QEMU})
if(NAV_CROSS_QEMU_PROGRAM)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${NAV_CROSS_QEMU_PROGRAM} -L /usr/${NAV_CROSS_TRIPLE})
endif()

# The Debian architecture of the packages CPack makes (cmake/Packaging.cmake).
set(NAV_DEB_ARCH ${NAV_CROSS_DEB_ARCH} CACHE STRING "Debian architecture of the packages")

# -ffp-contract=off: g++ fuses a * b + c into one FMA instruction on ARM (in C++ even with
# -std=c++20), which rounds once instead of twice; the x86-64 baseline has no FMA. Without fusing,
# the robot computes the same doubles as the laptop's simulation and so makes the same
# decisions: tests/cross/same_decisions.sh compares them (with fusing, the gdwa-rhc run's
# commands differed from cycle 55 on). nav-bench on the robot measures what it costs.
# -Wno-psabi: g++ notes on ARM that the passing of some std::pair arguments changed in GCC 10.1;
# everything here is built by one compiler, nothing mixes with code from an older one.
set(CMAKE_CXX_FLAGS_INIT "-ffp-contract=off -Wno-psabi")
