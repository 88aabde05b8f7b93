# Hardware seam: CAN backends, clocks, real-time set-up, service supervision. Built with the
# firmware rules.
# base/ is the lowest layer of the project (Status, EventCounter, TimeNs, the build guard): it
# includes only the standard library, hal/ builds on it and firmware/ builds on both, so the
# folders depend one way (tests/static/check_layering.sh).
dp_firmware_library(dp_base INTERFACE)

dp_firmware_library(dp_hal_time STATIC SOURCES time/monotonic_clock.cpp time/scaled_clock.cpp
                                        time/realtime_clock.cpp)
target_link_libraries(dp_hal_time PUBLIC dp_base)

dp_firmware_library(dp_hal_can STATIC SOURCES can/socketcan_bus.cpp)
target_link_libraries(dp_hal_can PUBLIC dp_hal_time dp_base)

dp_firmware_library(dp_hal_rt STATIC SOURCES rt/realtime_setup.cpp)
target_link_libraries(dp_hal_rt PUBLIC dp_base)

# Service supervision: systemd's notify protocol (READY, WATCHDOG, STOPPING), issue 15.
dp_firmware_library(dp_hal_supervision STATIC SOURCES supervision/service_notifier.cpp)
target_link_libraries(dp_hal_supervision PUBLIC dp_base)
