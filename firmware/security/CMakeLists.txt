# Authenticated control-bus frames (issue 16): SipHash-2-4, signer and verifier, key files.
dp_firmware_library(dp_security STATIC SOURCES siphash.cpp frame_auth.cpp key_file.cpp)
target_link_libraries(dp_security PUBLIC dp_hal_can dp_common)
