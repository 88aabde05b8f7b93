# dp_add_gtest(<name> SOURCES ... [LIBS ...] [LABELS ...])
# A GoogleTest executable whose test cases are registered one by one with ctest. In a cross
# build the label "unit" becomes "cross" and ctest runs the binary through
# CMAKE_CROSSCOMPILING_EMULATOR (qemu-user, set by the toolchain file).
include_guard(GLOBAL)

function(dp_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main GTest::gmock dp_warnings)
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
