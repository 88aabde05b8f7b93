dp_add_gtest(protocol_test
  SOURCES signal_codec_test.cpp e2e_test.cpp dbc_match_test.cpp nmea2000_id_test.cpp
          fast_packet_test.cpp iso_address_claim_test.cpp sid_sequence_test.cpp
  LIBS dp_protocol dp_dbc_parser
  LABELS unit)
dp_path_definitions(protocol_test DP_DBC_PATH "${PROJECT_SOURCE_DIR}/firmware/protocol/dp_can.dbc")
