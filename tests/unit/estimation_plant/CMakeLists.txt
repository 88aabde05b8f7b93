# Plant-in-the-loop checks of firmware/estimation (issue 5): the sim_host plant in-process with
# the firmware Estimator, PID and ThrustAllocator (built only with sim_host; label unit).
dp_add_gtest(estimation_plant_test
  SOURCES plant_loop.cpp convergence_test.cpp sensor_fault_plant_test.cpp
          data_agreement_test.cpp
  LIBS dp_estimation dp_allocation dp_vessel_default dp_control dp_tools_config dp_plant dp_common
  LABELS unit)
target_include_directories(estimation_plant_test PRIVATE "${PROJECT_SOURCE_DIR}")
dp_path_definitions(estimation_plant_test
  DP_CONDITION1_SCENARIO "${PROJECT_SOURCE_DIR}/sim_host/data/scenarios/paper_condition1_fixed_thrust.toml"
  DP_TABLE2_VESSEL "${PROJECT_SOURCE_DIR}/firmware/config/vessels/paper_ship_76m/control_model.json"
  DP_PID_CONFIG "${PROJECT_SOURCE_DIR}/firmware/config/vessels/paper_ship_76m/pid.json"
  DP_SENSOR_FILE "${PROJECT_SOURCE_DIR}/sim_host/data/sensors/paper_ship_sensors.json"
  DP_VESSEL_FILE "${PROJECT_SOURCE_DIR}/sim_host/data/vessels/paper_ship_76m_6dof.json"
  DP_THRUSTER_LAYOUT_FILE "${PROJECT_SOURCE_DIR}/firmware/config/vessels/paper_ship_76m/thrusters.json")
