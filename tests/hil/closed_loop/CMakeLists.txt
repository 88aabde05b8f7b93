# Closed-loop HIL tests of issue 7 (label hil): dpfw and dp-plant-node as separate processes on
# vcan0/vcan1 (the script calls run_with_vcan.sh itself, in VM mode with the guest's
# instruction-counted virtual clock, README.md), then host-side checks under /usr/bin/python3
# (python3-canmatrix). They need the plant (sim_host).
if(NOT DP_BUILD_SIM_HOST)
  return()
endif()
add_test(NAME hil.closed_loop_paper_move
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/run_paper_move.sh" "${PROJECT_BINARY_DIR}"
          "${CMAKE_CURRENT_BINARY_DIR}/paper_move" --time-scale 1 --move-s 500 --clock virtual
  WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
set_tests_properties(hil.closed_loop_paper_move PROPERTIES LABELS hil RUN_SERIAL TRUE TIMEOUT 900)
