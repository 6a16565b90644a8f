# Cross build for armhf robot computers (32-bit Raspberry Pi OS, ARMv7 boards with VFPv3 and a
# hard-float ABI) with Debian's cross toolchain and multiarch libraries; scripts/cross.sh armhf
# installs them and uses this file. docs/deployment.md.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(NAV_CROSS_TRIPLE arm-linux-gnueabihf)
set(NAV_CROSS_DEB_ARCH armhf)
set(NAV_CROSS_QEMU qemu-arm)
include(${CMAKE_CURRENT_LIST_DIR}/debian-multiarch.cmake)
