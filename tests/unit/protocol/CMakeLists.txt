dp_add_gtest(protocol_test
  SOURCES signal_codec_test.cpp e2e_test.cpp dbc_match_test.cpp nmea2000_id_test.cpp
  LIBS dp_protocol dp_dbc_parser
  LABELS unit)
# On the one source that reads it (a clone's path in a compile command costs ccache's direct
# lookup in every fresh clone: sim_host/tools/CMakeLists.txt).
set_source_files_properties(dbc_match_test.cpp PROPERTIES COMPILE_DEFINITIONS
  DP_DBC_PATH="${PROJECT_SOURCE_DIR}/firmware/protocol/dp_can.dbc")
