# dpfw on real vcan (label hil): frames accepted, filtered and rejected as specified, the sensor
# interface going down and up while running, and dpctl engaging and disengaging DP. The frame
# logs are written at build time by dpfw_hil_player and replayed with canplayer in the guest.
add_executable(dpfw_hil_player dpfw_hil_player.cpp)
target_link_libraries(dpfw_hil_player PRIVATE dp_app_node dp_vessel_default dp_host_cli dp_warnings)
target_include_directories(dpfw_hil_player PRIVATE "${PROJECT_SOURCE_DIR}")

set(_dp_logs "${CMAKE_CURRENT_BINARY_DIR}/logs")
# The player sends as the vessel package's devices do (sensors.json, thrusters.json).
file(GLOB _dp_vessel_files CONFIGURE_DEPENDS
  "${PROJECT_SOURCE_DIR}/firmware/config/vessels/paper_ship_76m/*.json")
set(_dp_player $<TARGET_FILE:dpfw_hil_player>)
add_custom_command(
  OUTPUT "${_dp_logs}/frames.log" "${_dp_logs}/rest_control.log" "${_dp_logs}/rest_sensors_a.log"
         "${_dp_logs}/rest_sensors_b.log" "${_dp_logs}/dpctl_control.log"
         "${_dp_logs}/dpctl_sensors.log"
  COMMAND ${CMAKE_COMMAND} -E make_directory "${_dp_logs}"
  COMMAND ${_dp_player} "${_dp_logs}/frames.log" --from-s 0 --to-s 8 --sensors --control --heartbeat --bad
  COMMAND ${_dp_player} "${_dp_logs}/rest_control.log" --from-s 0 --to-s 40 --control --heartbeat
  COMMAND ${_dp_player} "${_dp_logs}/rest_sensors_a.log" --from-s 0 --to-s 5 --sensors
  COMMAND ${_dp_player} "${_dp_logs}/rest_sensors_b.log" --from-s 8 --to-s 14 --sensors
  COMMAND ${_dp_player} "${_dp_logs}/dpctl_control.log" --from-s 0 --to-s 60 --control
  COMMAND ${_dp_player} "${_dp_logs}/dpctl_sensors.log" --from-s 0 --to-s 60 --sensors
  DEPENDS dpfw_hil_player ${_dp_vessel_files}
  COMMENT "dpfw HIL frame logs")
add_custom_target(dpfw_hil_logs ALL DEPENDS "${_dp_logs}/frames.log")

# Every absolute path on the command line is shared into the VM and every ELF file on it gets its
# shared libraries copied in (tests/hil/README.md).
# The supervisor's end of systemd's notify protocol, for dpfw's READY/WATCHDOG (issue 15).
add_executable(notify_listener notify_listener.cpp)
target_link_libraries(notify_listener PRIVATE dp_warnings)

foreach(_dp_case frames ifdown dpctl)
  dp_add_hil_test(dpfw_${_dp_case} TIMEOUT 240
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/dpfw_hil.sh" ${_dp_case} $<TARGET_FILE:dpfw>
            $<TARGET_FILE:dpctl> "${_dp_logs}"
            "${PROJECT_SOURCE_DIR}/firmware/config/vessels/paper_ship_76m"
            $<TARGET_FILE:notify_listener>)
endforeach()
