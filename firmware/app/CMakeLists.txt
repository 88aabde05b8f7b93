# The DP application's cycle stages that talk to the buses: decode + validate (through the
# sensor registry), encode.
dp_firmware_library(dp_app_io STATIC
  SOURCES field_reader.cpp sensor_registry.cpp frame_decoder.cpp frame_encoder.cpp)
target_link_libraries(dp_app_io PUBLIC dp_protocol dp_hal_can dp_common dp_math)

# The fixed-rate schedule: absolute deadlines, overrun and slip counting, latency percentiles.
dp_firmware_library(dp_app_timing STATIC SOURCES loop_timer.cpp latency_histogram.cpp)
target_link_libraries(dp_app_timing PUBLIC dp_common)

# The whole firmware cycle (DpNode): modes, setpoint reference model, alarms, and the default
# config of the paper's vessel from the data files (constexpr headers generated at configure
# time, toolchain/cmake/DpJsonHeader.cmake).
include("${PROJECT_SOURCE_DIR}/toolchain/cmake/DpJsonHeader.cmake")
set(_dp_app_gen "${CMAKE_CURRENT_BINARY_DIR}/generated")
foreach(_dp_json IN ITEMS vessels/northern_clipper_3dof controllers/nmpc_ship
                          controllers/pid_baseline dpfw_paper_vessel)
  get_filename_component(_dp_stem "${_dp_json}" NAME)
  dp_json_to_header("${PROJECT_SOURCE_DIR}/firmware/config/${_dp_json}.json"
    "${_dp_app_gen}/firmware/config/${_dp_stem}.hpp" dp::config::${_dp_stem})
endforeach()

dp_firmware_library(dp_app_node STATIC
  SOURCES dp_node.cpp controller_registry.cpp mode_logic.cpp setpoint_reference.cpp wind_check.cpp
          thruster_monitor.cpp attitude_check.cpp
          paper_node_config.cpp)
target_include_directories(dp_app_node PRIVATE "${_dp_app_gen}")
target_link_libraries(dp_app_node PUBLIC dp_app_io dp_estimation dp_control dp_allocation
                                         dp_hal_can dp_hal_time dp_common Eigen3::Eigen)
