# CAN protocol: signal codec, message table (mirrors dp_can.dbc), NMEA 2000 identifiers, E2E.
dp_firmware_library(dp_protocol STATIC SOURCES signal_codec.cpp message_table.cpp e2e.cpp
                    fast_packet.cpp gnss_position_data.cpp iso_address_claim.cpp)
target_link_libraries(dp_protocol PUBLIC dp_common)
