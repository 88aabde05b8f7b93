# Unit tests of firmware/control (label unit; cross in cross builds).
dp_add_gtest(control_test
  SOURCES output_jet_test.cpp nmpc_law_test.cpp box_qp3_test.cpp closed_loop_test.cpp
          pid_stability_test.cpp nmpc_axis_horizon_test.cpp
  LIBS dp_control dp_control_analysis dp_app_node dp_vessel_default
  LABELS unit)

# The nmpc-eval host command (sim_host/tools), run as a subprocess; host builds only.
if(TARGET nmpc-eval)
  dp_add_gtest(nmpc_eval_test
    SOURCES nmpc_eval_test.cpp
    LIBS dp_control
    LABELS unit)
  dp_path_definitions(nmpc_eval_test NMPC_EVAL_PATH "$<TARGET_FILE:nmpc-eval>")
  add_dependencies(nmpc_eval_test nmpc-eval)
endif()

# The nmpc-tune host command, run as a subprocess; host builds only.
if(TARGET nmpc-tune)
  dp_add_gtest(nmpc_tune_test
    SOURCES nmpc_tune_test.cpp
    LABELS unit)
  dp_path_definitions(nmpc_tune_test NMPC_TUNE_PATH "$<TARGET_FILE:nmpc-tune>"
    DP_MSS_VESSEL "${PROJECT_SOURCE_DIR}/firmware/config/vessels/mss_supply_3dof.json")
  add_dependencies(nmpc_tune_test nmpc-tune)
endif()
