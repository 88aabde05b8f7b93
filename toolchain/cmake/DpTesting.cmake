# dp_add_gtest(<name> SOURCES ... [LIBS ...] [LABELS ...] [LONG_EXCEPT <gtest patterns>])
# A GoogleTest executable whose test cases are registered one by one with ctest. In a cross
# build the label "unit" becomes "cross" and ctest runs the binary through
# CMAKE_CROSSCOMPILING_EMULATOR (qemu-user, set by the toolchain file).
# LONG_EXCEPT (':'-separated gtest patterns): every test case of the binary that matches none of
# them is labelled "unit_long" instead of "unit". For a binary of many long runs through one
# code path: the matching cases stand for the rest where a run is costly (host-unit runs both
# labels, asan-unit only "unit", for CI time). One label, not "unit" plus "long":
# gtest_discover_tests flattens its PROPERTIES, so a test gets one label there.
include_guard(GLOBAL)

function(dp_add_gtest name)
  cmake_parse_arguments(ARG "" "LONG_EXCEPT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main GTest::gmock dp_warnings)
  target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}")  # tests/support/...
  set(labels ${ARG_LABELS})
  if(CMAKE_CROSSCOMPILING)
    list(TRANSFORM labels REPLACE "^unit$" "cross")
  endif()
  if(NOT ARG_LONG_EXCEPT)
    gtest_discover_tests(${name}
      TEST_PREFIX "${name}."
      DISCOVERY_MODE PRE_TEST
      DISCOVERY_TIMEOUT 60
      PROPERTIES LABELS "${labels}")
    return()
  endif()
  if(NOT labels STREQUAL "unit" OR CMAKE_CROSSCOMPILING)
    message(FATAL_ERROR "dp_add_gtest(${name}): LONG_EXCEPT needs LABELS unit, a host build")
  endif()
  # Two registrations of one binary: the matching cases ("unit"), and the others ("unit_long").
  gtest_discover_tests(${name}
    TEST_PREFIX "${name}."
    TEST_FILTER "${ARG_LONG_EXCEPT}"
    DISCOVERY_MODE PRE_TEST
    DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS unit)
  gtest_discover_tests(${name}
    TEST_PREFIX "${name}."
    TEST_FILTER "-${ARG_LONG_EXCEPT}"
    DISCOVERY_MODE PRE_TEST
    DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS unit_long)
endfunction()

# dp_add_benchmark(<name> SOURCES ... [LIBS ...])
# A Google Benchmark executable, registered with ctest under the label "bench" (never part of the
# test command's pass/fail; run with `ctest --preset host-bench` or the binary directly).
function(dp_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  if(NOT DP_BUILD_BENCH)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark_main dp_warnings)
  add_test(NAME bench.${name} COMMAND ${name} --benchmark_min_time=0.2)
  set_tests_properties(bench.${name} PROPERTIES LABELS bench)
endfunction()
