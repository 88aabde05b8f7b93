# Plant-in-the-loop checks of firmware/estimation (issue 5): the sim_host plant in-process with
# the firmware Estimator, PID and ThrustAllocator (built only with sim_host; label unit).
dp_add_gtest(estimation_plant_test
  SOURCES plant_loop.cpp convergence_test.cpp sensor_fault_plant_test.cpp
          data_agreement_test.cpp
  LIBS dp_estimation dp_allocation dp_control dp_tools_config dp_plant dp_common
  LABELS unit)
target_include_directories(estimation_plant_test PRIVATE "${PROJECT_SOURCE_DIR}")
# The files' paths only on the sources that read them (a clone's absolute path in a compile
# command costs ccache's direct lookup in every fresh clone: sim_host/tools/CMakeLists.txt).
set(_dp_plant_loop_files
  DP_CONDITION1_SCENARIO="${PROJECT_SOURCE_DIR}/sim_host/data/scenarios/paper_condition1_fixed_thrust.toml"
  DP_TABLE2_VESSEL="${PROJECT_SOURCE_DIR}/firmware/config/vessels/northern_clipper_3dof.json"
  DP_PID_CONFIG="${PROJECT_SOURCE_DIR}/firmware/config/controllers/pid_baseline.json")
set(_dp_data_agreement_files
  DP_SENSOR_FILE="${PROJECT_SOURCE_DIR}/sim_host/data/sensors/paper_ship_sensors.json"
  DP_VESSEL_FILE="${DP_ESTIMATION_FEEDFORWARD_VESSEL_FILE}"
  DP_THRUSTER_LAYOUT_FILE="${PROJECT_SOURCE_DIR}/firmware/config/thrusters_paper_vessel.json")
set_source_files_properties(plant_loop.cpp PROPERTIES COMPILE_DEFINITIONS "${_dp_plant_loop_files}")
set_source_files_properties(data_agreement_test.cpp
  PROPERTIES COMPILE_DEFINITIONS "${_dp_data_agreement_files}")
