# Full-plant speed benchmark (label bench): simulated seconds per wall second.
dp_add_benchmark(plant_benchmark
  SOURCES plant_benchmark.cpp
  LIBS dp_plant)
if(TARGET plant_benchmark)
  target_compile_definitions(plant_benchmark PRIVATE
    DP_PLANT_DATA_DIR="${PROJECT_SOURCE_DIR}/sim_host/data"
    DP_THRUSTER_LAYOUT_FILE="${PROJECT_SOURCE_DIR}/firmware/config/vessels/paper_ship_76m/thrusters.json")
endif()
