# Vocabulary shared by the whole core: Status, EventCounter, TimeNs. Header-only.
dp_firmware_library(dp_common INTERFACE)
