# The DP application's cycle stages that talk to the buses: decode + validate, encode.
dp_firmware_library(dp_app_io STATIC SOURCES frame_decoder.cpp frame_encoder.cpp)
target_link_libraries(dp_app_io PUBLIC dp_protocol dp_hal_can dp_common)

# The fixed-rate schedule: absolute deadlines, overrun and slip counting, latency percentiles.
dp_firmware_library(dp_app_timing STATIC SOURCES loop_timer.cpp latency_histogram.cpp)
target_link_libraries(dp_app_timing PUBLIC dp_common)
