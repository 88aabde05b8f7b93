# DpNode in-process against PlantNode + the plant over two in-memory buses (lock-step SIL,
# label unit): 10 000 cycles with zero heap allocations in run_cycle, no NaN on the buses,
# station keeping and the paper's move in environment condition 2.
dp_add_gtest(app_plant_test
  SOURCES app_plant_test.cpp
  LIBS dp_plant_node dp_app_node dp_operator dp_alloc_counter
  LABELS unit)
dp_path_definitions(app_plant_test DP_PLANT_DATA_DIR "${PROJECT_SOURCE_DIR}/sim_host/data")
