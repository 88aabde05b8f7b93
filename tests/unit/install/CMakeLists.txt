# The install tree and the Debian package of dpfw (issue 15). install.tree: files, modes, the
# systemd unit, the installed dpfw with the installed vessel package (host builds: it runs the
# installed program). install.deb_<arch>: the package cpack makes in this build (host: amd64,
# label unit; cross builds: arm64 / armhf, label cross; armhf's phase runs only this test).
if(NOT CMAKE_CROSSCOMPILING)
  add_test(NAME install.tree
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/check_install.sh" "${PROJECT_BINARY_DIR}" "${PROJECT_SOURCE_DIR}")
  set_tests_properties(install.tree PROPERTIES LABELS unit)
  set(_dp_label unit)
else()
  set(_dp_label cross)
endif()
add_test(NAME install.deb_${DP_DEB_ARCHITECTURE}
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/check_deb.sh" "${PROJECT_BINARY_DIR}" "${PROJECT_SOURCE_DIR}"
          "${DP_DEB_ARCHITECTURE}")
set_tests_properties(install.deb_${DP_DEB_ARCHITECTURE} PROPERTIES LABELS ${_dp_label})
# Issue 18: the operator station's package (host builds: sim_host is not cross-built).
if(TARGET dp-station)
  add_test(NAME install.station_deb
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/check_station_deb.sh" "${PROJECT_BINARY_DIR}" "${PROJECT_SOURCE_DIR}")
  set_tests_properties(install.station_deb PROPERTIES LABELS unit)
endif()
