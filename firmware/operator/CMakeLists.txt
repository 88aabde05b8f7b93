# The operator panel's side of the control bus (dpctl, SIL runner, HIL tests).
dp_firmware_library(dp_operator STATIC SOURCES operator_panel.cpp)
target_link_libraries(dp_operator PUBLIC dp_security dp_app_io dp_protocol dp_hal_can dp_common)
