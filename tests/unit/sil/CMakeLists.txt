# SIL runner: metrics on analytic responses, scenario loading/refusal, dp-sim end to end (60 s).
dp_add_gtest(sil_metrics_test
  SOURCES metrics_test.cpp
  LIBS dp_sil_metrics
  LABELS unit)

dp_add_gtest(sil_scenario_test
  SOURCES sil_scenario_test.cpp
  LIBS dp_sil
  LABELS unit)
dp_path_definitions(sil_scenario_test DP_SIL_SCENARIO_DIR "${PROJECT_SOURCE_DIR}/sim_host/scenarios")

dp_add_gtest(dp_sim_e2e_test
  SOURCES dp_sim_e2e_test.cpp
  LIBS dp_sil
  LABELS unit)
dp_path_definitions(dp_sim_e2e_test
  DP_SIM_EXE "$<TARGET_FILE:dp-sim>"
  DP_SIL_SCENARIO_DIR "${PROJECT_SOURCE_DIR}/sim_host/scenarios")
add_dependencies(dp_sim_e2e_test dp-sim)

# The station-keeping sets with each vessel's firmware default (issue 12's goals; one test per
# scenario): the paper's vessel (station_keeping/) and the MSS supply vessel (mss_supply/, issue
# 14). Every scenario is one DpNode run of 900-1260 s through the same code; five of them
# (condition 1 in waves, condition 2 with 1 Hz GNSS, a move; the second vessel's hold and move)
# stand for the sets where a run is costly: the others are labelled "unit_long", which the asan
# test preset leaves out (under ASan the set took
# 388 of the 970 s of summed test time, 11-18 s a scenario, measured 2026-12-17 at load 5-6).
if(TARGET dp-tune)
  dp_add_gtest(station_keeping_set_test
    SOURCES station_keeping_set_test.cpp
    LIBS dp_sil
    LABELS unit
    LONG_EXCEPT "*/station_keeping_hold_c1_env045:*/station_keeping_hold_c2_gnss1hz:*/station_keeping_move_c2_across_north:*/mss_supply_hold_c2_env090:*/mss_supply_move_c2_100m_30deg")
  dp_path_definitions(station_keeping_set_test
    DP_SIL_SCENARIO_DIR "${PROJECT_SOURCE_DIR}/sim_host/scenarios")

  # dp-tune end to end (subprocess).
  dp_add_gtest(dp_tune_test
    SOURCES dp_tune_test.cpp
    LIBS dp_sil
    LABELS unit)
  dp_path_definitions(dp_tune_test
    DP_TUNE_EXE "$<TARGET_FILE:dp-tune>"
    DP_SIL_SCENARIO_DIR "${PROJECT_SOURCE_DIR}/sim_host/scenarios")
  add_dependencies(dp_tune_test dp-tune)
endif()

# Fault timelines (issue 13): the loader's refusals and the injector, then one closed-loop SIL
# run per timeline of sim_host/scenarios/faults/timelines/ (about 1 s each).
dp_add_gtest(fault_timeline_test
  SOURCES fault_timeline_test.cpp
  LIBS dp_sil
  LABELS unit)
dp_path_definitions(fault_timeline_test
  DP_SIL_SCENARIO_DIR "${PROJECT_SOURCE_DIR}/sim_host/scenarios")
dp_add_gtest(failure_mode_test
  SOURCES failure_mode_test.cpp
  LIBS dp_sil
  LABELS unit)
dp_path_definitions(failure_mode_test
  DP_SIL_SCENARIO_DIR "${PROJECT_SOURCE_DIR}/sim_host/scenarios")

# A redundant pair of controllers in the closed loop (issue 13).
dp_add_gtest(redundant_pair_test
  SOURCES redundant_pair_test.cpp
  LIBS dp_sil
  LABELS unit)
dp_path_definitions(redundant_pair_test
  DP_SIL_SCENARIO_DIR "${PROJECT_SOURCE_DIR}/sim_host/scenarios")

# The SIL's bus faults on a memory bus (issue 13).
dp_add_gtest(bus_fault_channel_test
  SOURCES bus_fault_channel_test.cpp
  LIBS dp_sil
  LABELS unit)
