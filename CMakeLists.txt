# DP control firmware with analytic NMPC: top-level build.
# Layout: firmware/ (control core), hal/ (hardware seam), sim_host/ (plant, host tools),
# tests/ (unit, hil, cross, fuzz, bench), toolchain/ (toolchain files, host set-up, CMake helpers).
cmake_minimum_required(VERSION 3.25)
project(dp_nmpc VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/toolchain/cmake")

# Compiler cache (Debian ccache) when present: repeated builds (CI's fresh clones on one machine,
# the five presets) recompile only what changed. tests/run_all.sh sets CCACHE_BASEDIR and
# CCACHE_NOHASHDIR so that clones in different directories share it. DP_CCACHE=OFF disables it.
option(DP_CCACHE "Use ccache as the compiler launcher when it is installed" ON)
if(DP_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(DP_CCACHE_PROGRAM ccache)
  if(DP_CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER "${DP_CCACHE_PROGRAM}")
  endif()
endif()

# sim_host needs host-only libraries (plots, config parsers, optimisers): a cross build
# (the DP control computer) builds only firmware/, hal/ and their unit tests, and with
# DP_BUILD_PLANT_NODE the plant process.
if(CMAKE_CROSSCOMPILING)
  set(_dp_sim_default OFF)
else()
  set(_dp_sim_default ON)
endif()
option(DP_BUILD_SIM_HOST "Build sim_host (plant, SIL tools)" ${_dp_sim_default})
option(DP_BUILD_IPOPT_PEER
  "Build the IPOPT peer controllers in sim_host/peer (Debian coinor-libipopt-dev)" ${_dp_sim_default})
# A cross build for a 64-bit ARM computer (preset aarch64) also builds the plant process, so
# that the arm64 package runs closed loop against it in an arm64 VM (issue 15;
# tests/hil/closed_loop/README.md).
option(DP_BUILD_PLANT_NODE "Build dp-plant-node even without the rest of sim_host (cross builds)" OFF)
option(DP_BUILD_TESTS "Build the test suites" ON)
option(DP_FUZZ "Build the fuzz targets with libFuzzer (clang; preset fuzz)" OFF)
option(DP_BUILD_BENCH "Build the benchmarks (Google Benchmark)" ${_dp_sim_default})

include(DpBuildFlags)   # dp_warnings, dp_firmware_flags, dp_check_firmware_targets()
include(DpDependencies) # Eigen3, GTest (Debian package or /usr/src/googletest when cross), benchmark
include(DpPaths)        # dp_path_definitions(): clone paths for code, ccache hits across clones

add_subdirectory(firmware)
add_subdirectory(hal)
if(DP_BUILD_SIM_HOST OR DP_BUILD_PLANT_NODE)
  add_subdirectory(sim_host)
endif()
# The Debian package of dpfw: `cpack` in the build directory (toolchain/cmake/DpPackage.cmake).
include(DpPackage)
if(DP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Fails the configure step if a target under firmware/ or hal/ lost -fno-exceptions/-fno-rtti.
dp_check_firmware_targets(firmware hal)
