# Cross build for 64-bit ARM DP control computers (Debian: g++-aarch64-linux-gnu).
# Unit tests run under qemu-user with the cross sysroot (Debian: qemu-user).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(DP_CROSS_TRIPLE aarch64-linux-gnu)
include("${CMAKE_CURRENT_LIST_DIR}/cmake/DpCrossCommon.cmake")
