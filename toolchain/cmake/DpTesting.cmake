# dp_add_gtest(<name> SOURCES ... [LIBS ...] [LABELS ...])
# A GoogleTest executable whose test cases are registered one by one with ctest. In a cross
# build the label "unit" becomes "cross" and ctest runs the binary through
# CMAKE_CROSSCOMPILING_EMULATOR (qemu-user, set by the toolchain file).
include_guard(GLOBAL)

function(dp_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main GTest::gmock dp_warnings)
  target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}")  # tests/support/...
  set(labels ${ARG_LABELS})
  if(CMAKE_CROSSCOMPILING)
    list(TRANSFORM labels REPLACE "^unit$" "cross")
  endif()
  gtest_discover_tests(${name}
    TEST_PREFIX "${name}."
    DISCOVERY_MODE PRE_TEST
    DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS "${labels}")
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
