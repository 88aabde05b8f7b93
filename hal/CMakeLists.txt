# Hardware seam: CAN backends, clocks. Built with the firmware rules (dp_firmware_library).
dp_firmware_library(dp_hal_time STATIC SOURCES time/monotonic_clock.cpp)

dp_firmware_library(dp_hal_can STATIC SOURCES can/socketcan_bus.cpp)
target_link_libraries(dp_hal_can PUBLIC dp_hal_time)
