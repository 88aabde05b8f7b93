# Capability analysis (sim_host/capability): the DNV table, the plant's mean loads against hand
# calculations, Level 1 against a hand calculation, its sanity properties on both vessels, and
# the study file's refusals.
dp_add_gtest(capability_test
  SOURCES mean_loads_test.cpp level1_test.cpp capability_study_test.cpp load_balance_test.cpp
  LIBS dp_capability
  LABELS unit)
dp_path_definitions(capability_test
  DP_CAPABILITY_STUDY_DIR "${PROJECT_SOURCE_DIR}/sim_host/capability/studies"
  DP_PLANT_DATA_DIR "${PROJECT_SOURCE_DIR}/sim_host/data")
