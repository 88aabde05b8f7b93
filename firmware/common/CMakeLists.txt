# The control core's own shared vocabulary (capacities) on top of the base layer hal/base/
# (Status, EventCounter, TimeNs), which hal/ and firmware/ both use. Header-only.
dp_firmware_library(dp_common INTERFACE)
target_link_libraries(dp_common INTERFACE dp_base)
