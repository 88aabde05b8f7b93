# Shared part of the cross toolchain files. Expects DP_CROSS_TRIPLE and CMAKE_SYSTEM_PROCESSOR.
set(CMAKE_C_COMPILER "${DP_CROSS_TRIPLE}-gcc")
set(CMAKE_CXX_COMPILER "${DP_CROSS_TRIPLE}-g++")
set(_dp_sysroot "/usr/${DP_CROSS_TRIPLE}")
set(CMAKE_FIND_ROOT_PATH "${_dp_sysroot}")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
# Eigen 3 is header-only and architecture-independent: its CMake package in /usr/share serves.
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)

if(CMAKE_SYSTEM_PROCESSOR STREQUAL "arm")
  set(_dp_qemu qemu-arm)
else()
  set(_dp_qemu "qemu-${CMAKE_SYSTEM_PROCESSOR}")
endif()
find_program(DP_QEMU_USER "${_dp_qemu}")
if(NOT DP_QEMU_USER)
  message(FATAL_ERROR "${_dp_qemu} not found: run toolchain/setup-host.sh (Debian package qemu-user)")
endif()
# -L: where qemu-user finds the target's dynamic loader and libraries.
set(CMAKE_CROSSCOMPILING_EMULATOR "${DP_QEMU_USER};-L;${_dp_sysroot}")
