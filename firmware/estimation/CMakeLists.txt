# State estimation (firmware rules: dp_firmware_library). The default config comes from data
# files turned into constexpr headers at configure time (the firmware never parses JSON):
#   firmware/config/estimation_paper_vessel.json  observer gains, sensors (dp_json_to_header;
#                                                 toolchain/cmake/DpJsonHeader.cmake)
#   its "observer_model_file"      -> M, D of the observer (Table 2 3-DOF model)
#   its "feedforward_vessel_file"  -> wind and horizontal fluid-memory data of the vessel file
#                                     the plant loads (DpVesselFeedForward.cmake): one source,
#                                     no copy.
include("${PROJECT_SOURCE_DIR}/toolchain/cmake/DpJsonHeader.cmake")
include("${CMAKE_CURRENT_SOURCE_DIR}/DpVesselFeedForward.cmake")

set(_dp_est_gen "${CMAKE_CURRENT_BINARY_DIR}/generated")
set(_dp_est_json "${PROJECT_SOURCE_DIR}/firmware/config/estimation_paper_vessel.json")
dp_json_to_header("${_dp_est_json}"
  "${_dp_est_gen}/firmware/config/estimation_paper_vessel.hpp" dp::config::estimation_paper_vessel)
file(READ "${_dp_est_json}" _dp_est_doc)
string(JSON _dp_est_model GET "${_dp_est_doc}" observer_model_file value)
string(JSON _dp_est_vessel GET "${_dp_est_doc}" feedforward_vessel_file value)
dp_json_to_header("${PROJECT_SOURCE_DIR}/${_dp_est_model}"
  "${_dp_est_gen}/firmware/config/estimation_observer_model.hpp"
  dp::config::estimation_observer_model)
dp_vessel_feedforward_header("${PROJECT_SOURCE_DIR}/${_dp_est_vessel}"
  "${_dp_est_gen}/firmware/config/estimation_feedforward_vessel.hpp"
  dp::config::estimation_feedforward_vessel)
# For tests that check the generated data against the files they came from.
set(DP_ESTIMATION_FEEDFORWARD_VESSEL_FILE "${PROJECT_SOURCE_DIR}/${_dp_est_vessel}" CACHE INTERNAL "")

dp_firmware_library(dp_estimation STATIC
  SOURCES geodesy.cpp reference_set.cpp passive_observer.cpp fluid_memory.cpp wind_model.cpp
          estimator.cpp paper_vessel_config.cpp)
target_include_directories(dp_estimation PUBLIC "${_dp_est_gen}")
target_link_libraries(dp_estimation PUBLIC Eigen3::Eigen dp_common dp_math)
