# Cross build for arm64 robot computers (Raspberry Pi 3/4/5 on a 64-bit OS, most ARM boards) with
# Debian's cross toolchain and multiarch libraries; scripts/cross.sh arm64 installs them and uses
# this file. docs/deployment.md.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(NAV_CROSS_TRIPLE aarch64-linux-gnu)
set(NAV_CROSS_DEB_ARCH arm64)
set(NAV_CROSS_QEMU qemu-aarch64)
include(${CMAKE_CURRENT_LIST_DIR}/debian-multiarch.cmake)
