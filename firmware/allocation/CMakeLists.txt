# Thrust allocation (firmware rules: dp_firmware_library). The default layout is generated from
# firmware/config/thrusters_paper_vessel.json and allocation_paper_vessel.json at configure time.
include("${PROJECT_SOURCE_DIR}/toolchain/cmake/DpJsonHeader.cmake")

set(_dp_alloc_gen "${CMAKE_CURRENT_BINARY_DIR}/generated")
dp_json_to_header("${PROJECT_SOURCE_DIR}/firmware/config/thrusters_paper_vessel.json"
  "${_dp_alloc_gen}/firmware/config/thrusters_paper_vessel.hpp" dp::config::thrusters_paper_vessel)
dp_json_to_header("${PROJECT_SOURCE_DIR}/firmware/config/allocation_paper_vessel.json"
  "${_dp_alloc_gen}/firmware/config/allocation_paper_vessel.hpp" dp::config::allocation_paper_vessel)

dp_firmware_library(dp_allocation STATIC
  SOURCES power_qp.cpp allocator.cpp paper_vessel_config.cpp)
target_include_directories(dp_allocation PUBLIC "${_dp_alloc_gen}")
target_link_libraries(dp_allocation PUBLIC Eigen3::Eigen dp_common dp_math)
