# Plant validation tests (label unit; also run in the asan preset).
dp_add_gtest(plant_test
  SOURCES kinematics_test.cpp fluid_memory_test.cpp vessel_loader_test.cpp
          vessel_dynamics_test.cpp wave_field_test.cpp thruster_test.cpp sensor_suite_test.cpp
          scenario_test.cpp
  LIBS dp_plant
  LABELS unit)
dp_path_definitions(plant_test
  DP_PLANT_DATA_DIR "${PROJECT_SOURCE_DIR}/sim_host/data"
  DP_PLANT_TABLE2_FILE "${PROJECT_SOURCE_DIR}/firmware/config/vessels/paper_ship_76m/control_model.json"
  # The one thruster layout, shared with the firmware allocator (plant k == allocator k).
  DP_THRUSTER_LAYOUT_FILE "${PROJECT_SOURCE_DIR}/firmware/config/vessels/paper_ship_76m/thrusters.json")
