# Test suites and their ctest labels:
#   unit  - host unit tests (fast)            cross - the unit tests of a cross build, under qemu-user,
#           and (aarch64) the arm64 package in closed loop in an arm64 VM
#   hil   - tests on real vcan (tests/hil/run_with_vcan.sh: host vcan or a qemu VM)
#   static - clang-tidy and formatting on firmware/, hal/ and sim_host/, cppcheck on firmware/ and hal/
#   fuzz  - short fuzz runs                   bench - benchmarks (never part of pass/fail)
#   unit_long - unit tests that repeat a code path other cases of their binary cover, at a high
#           cost (dp_add_gtest LONG_EXCEPT), and the capability campaign test (closed-loop runs:
#           about 10 s here, minutes under the sanitizers): host-unit runs them, asan-unit not
#   slurm - a small capability campaign through a single-node Slurm on this machine (tests/slurm)
include(DpTesting)

add_subdirectory(support)
add_subdirectory(unit)
add_subdirectory(fuzz)
if(NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(hil)
  add_subdirectory(static)
  add_subdirectory(bench)
  if(DP_BUILD_SIM_HOST)
    add_subdirectory(slurm)  # runs dp-capability
    add_subdirectory(station)  # dp-station: unit tests and the page in a browser
  endif()
elseif(DP_BUILD_PLANT_NODE)
  add_subdirectory(hil/closed_loop)  # the arm64 package closed loop in an arm64 VM (label cross)
endif()
