# HIL tests (label hil): each runs through run_with_vcan.sh, which brings up vcan0 and vcan1 on
# the host if it can, and otherwise boots Debian's stock kernel in a qemu VM. A HIL test never
# passes by skipping: if neither mode works, the runner fails and says why.
set(DP_HIL_RUNNER "${CMAKE_CURRENT_SOURCE_DIR}/run_with_vcan.sh")

# dp_add_hil_test(<name> COMMAND ... [TIMEOUT s])
function(dp_add_hil_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "COMMAND" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  add_test(NAME hil.${name}
    COMMAND "${DP_HIL_RUNNER}" --timeout ${ARG_TIMEOUT} -- ${ARG_COMMAND}
    WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
  # Host mode shares one vcan0/vcan1 pair: HIL tests never run concurrently.
  set_tests_properties(hil.${name} PROPERTIES LABELS hil RUN_SERIAL TRUE TIMEOUT ${ARG_TIMEOUT})
endfunction()

add_executable(socketcan_hil_test socketcan_hil_test.cpp)
target_link_libraries(socketcan_hil_test PRIVATE dp_hal_can dp_alloc_counter GTest::gtest_main dp_warnings)
dp_add_hil_test(socketcan COMMAND $<TARGET_FILE:socketcan_hil_test>)

# The harness itself (it calls the runner several times): frames cross vcan through can-utils,
# files come back to the host, exit status and timeouts propagate.
add_test(NAME hil.harness_selftest COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/selftest.sh"
  WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
set_tests_properties(hil.harness_selftest PROPERTIES LABELS hil RUN_SERIAL TRUE TIMEOUT 600)
add_subdirectory(dpfw)
add_subdirectory(security)  # before closed_loop: its attack run uses dp-rogue
add_subdirectory(closed_loop)
