# A throw-away project that must FAIL to configure: it defines a target under a "firmware"
# folder without dp_firmware_flags, the mistake dp_check_firmware_targets() exists to catch.
cmake_minimum_required(VERSION 3.25)
project(dp_firmware_flags_probe LANGUAGES CXX)
set(PROJECT_SOURCE_DIR "${DP_REAL_SOURCE_DIR}")
include("${DP_REAL_SOURCE_DIR}/toolchain/cmake/DpBuildFlags.cmake")
add_subdirectory(firmware)
set(PROJECT_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
dp_check_firmware_targets(firmware)
