# PlantNode over in-memory buses (label unit).
dp_add_gtest(plant_node_test
  SOURCES plant_node_test.cpp
  LIBS dp_plant_node dp_app_io
  LABELS unit)
dp_path_definitions(plant_node_test DP_PLANT_DATA_DIR "${PROJECT_SOURCE_DIR}/sim_host/data")
