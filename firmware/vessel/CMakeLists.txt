# The vessel package loader (start-up only, heap allowed before the run phase; README.md).
dp_firmware_library(dp_vessel_package STATIC SOURCES vessel_package.cpp)
target_include_directories(dp_vessel_package SYSTEM PRIVATE "${DP_NLOHMANN_JSON_LINK_DIR}")
target_link_libraries(dp_vessel_package PUBLIC dp_app_node)

# The default package of this source tree, for unit tests, benchmarks and host tools (not dpfw).
dp_firmware_library(dp_vessel_default STATIC SOURCES default_vessel.cpp)
target_link_libraries(dp_vessel_default PUBLIC dp_vessel_package)
dp_path_definitions(dp_vessel_default
  DP_DEFAULT_VESSEL_DIR "${PROJECT_SOURCE_DIR}/firmware/config/vessels/paper_ship_76m")
