# State estimation (firmware rules: dp_firmware_library). The default config is generated from
# firmware/config/estimation_paper_vessel.json at configure time (DpJsonHeader.cmake lives with
# the allocation code and is shared).
include("${PROJECT_SOURCE_DIR}/firmware/allocation/DpJsonHeader.cmake")

set(_dp_est_gen "${CMAKE_CURRENT_BINARY_DIR}/generated")
dp_json_to_header("${PROJECT_SOURCE_DIR}/firmware/config/estimation_paper_vessel.json"
  "${_dp_est_gen}/firmware/config/estimation_paper_vessel.hpp" dp::config::estimation_paper_vessel)

dp_firmware_library(dp_estimation STATIC
  SOURCES geodesy.cpp reference_set.cpp passive_observer.cpp fluid_memory.cpp wind_model.cpp
          estimator.cpp paper_vessel_config.cpp)
target_include_directories(dp_estimation PUBLIC "${_dp_est_gen}")
target_link_libraries(dp_estimation PUBLIC Eigen3::Eigen dp_common)
