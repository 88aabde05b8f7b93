# dp-station, the operator station (issue 18): its unit tests, and its page in a real browser
# (headless Debian Chromium through chromedriver and python3-selenium) on a committed HIL log.
# The live test on the HIL VM's bus is hil.station_live (tests/hil/closed_loop).
dp_add_gtest(station_test
  SOURCES bus_log_test.cpp operator_login_test.cpp station_test.cpp
  LIBS dp_station dp_plant_node dp_app_node dp_vessel_default dp_app_io
  LABELS unit)
dp_path_definitions(station_test DP_SOURCE_DIR "${PROJECT_SOURCE_DIR}")

add_test(NAME station.replay_browser
  COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/check_station_replay.py"
          $<TARGET_FILE:dp-station> "${PROJECT_SOURCE_DIR}/firmware/config/vessels/paper_ship_76m"
          "${CMAKE_CURRENT_SOURCE_DIR}/data/paper_move_hil_90s.log.xz"
          "${PROJECT_SOURCE_DIR}/firmware/protocol/dp_can.dbc"
          "${CMAKE_CURRENT_BINARY_DIR}/replay_browser")
set_tests_properties(station.replay_browser PROPERTIES LABELS unit TIMEOUT 180
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
