# The DP application's cycle stages that talk to the buses: decode + validate (through the
# sensor registry), encode.
dp_firmware_library(dp_app_io STATIC
  SOURCES field_reader.cpp sensor_registry.cpp address_book.cpp frame_decoder.cpp frame_encoder.cpp)
target_link_libraries(dp_app_io PUBLIC dp_protocol dp_hal_can dp_common dp_math)

# The fixed-rate schedule: absolute deadlines, overrun and slip counting, latency percentiles.
dp_firmware_library(dp_app_timing STATIC SOURCES loop_timer.cpp latency_histogram.cpp)
target_link_libraries(dp_app_timing PUBLIC dp_common)

# The whole firmware cycle (DpNode): modes, setpoint reference model, alarms, and the settings
# that do not depend on the vessel (firmware/config/dpfw_defaults.json, a constexpr header
# generated at configure time, toolchain/cmake/DpJsonHeader.cmake). Nothing vessel-specific is
# compiled in: that is the vessel package (firmware/vessel/).
include("${PROJECT_SOURCE_DIR}/toolchain/cmake/DpJsonHeader.cmake")
set(_dp_app_gen "${CMAKE_CURRENT_BINARY_DIR}/generated")
dp_json_to_header("${PROJECT_SOURCE_DIR}/firmware/config/dpfw_defaults.json"
  "${_dp_app_gen}/firmware/config/dpfw_defaults.hpp" dp::config::dpfw_defaults)

dp_firmware_library(dp_app_node STATIC
  SOURCES dp_node.cpp controller_registry.cpp mode_logic.cpp setpoint_reference.cpp wind_check.cpp
          thruster_monitor.cpp attitude_check.cpp alert_manager.cpp redundancy.cpp bus_load.cpp
          frame_loss_check.cpp
          node_defaults.cpp)
target_include_directories(dp_app_node PRIVATE "${_dp_app_gen}")
target_link_libraries(dp_app_node PUBLIC dp_app_io dp_security dp_estimation dp_control dp_allocation
                                         dp_hal_can dp_hal_time dp_common Eigen3::Eigen)
