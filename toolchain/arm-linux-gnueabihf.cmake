# Cross build for 32-bit ARM (ARMv7 hard-float) DP control computers
# (Debian: g++-arm-linux-gnueabihf). Unit tests run under qemu-arm with the cross sysroot.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(DP_CROSS_TRIPLE arm-linux-gnueabihf)
include("${CMAKE_CURRENT_LIST_DIR}/cmake/DpCrossCommon.cmake")
