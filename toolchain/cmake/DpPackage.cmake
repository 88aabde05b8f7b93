# The Debian package of dpfw (issue 15): `cpack -G DEB` in a build directory (host: amd64,
# aarch64: arm64, armhf: armhf) makes dpfw_<version>_<arch>.deb from the install component dpfw
# (firmware/programs/CMakeLists.txt: binaries, /etc/dpfw conffiles, the unit, sysusers, docs).
# Version: the project version + the commit (as dp::build_version(), read at configure time).
# Checked by tests/unit/install/check_deb.sh (contents, control fields, conffiles, lintian).
include_guard(GLOBAL)
include(GNUInstallDirs)

include("${CMAKE_CURRENT_LIST_DIR}/DpGitCommit.cmake")
dp_git_commit(_dp_commit "${PROJECT_SOURCE_DIR}")

# Debian architecture of the target.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
  set(_dp_arch arm64)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^arm")
  set(_dp_arch armhf)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
  set(_dp_arch amd64)
else()
  set(_dp_arch "${CMAKE_SYSTEM_PROCESSOR}")
endif()
set(DP_DEB_ARCHITECTURE "${_dp_arch}" CACHE INTERNAL "")

# conffiles: everything installed under /etc/dpfw.
set(_dp_conffiles "${PROJECT_BINARY_DIR}/debian/conffiles")
set(_dp_conf_text "${DP_INSTALL_ETC_DIR}/dpfw.json\n")
file(GLOB _dp_vessel_files "${PROJECT_SOURCE_DIR}/firmware/config/vessels/${DP_INSTALL_VESSEL}/*")
list(SORT _dp_vessel_files)
foreach(_dp_f IN LISTS _dp_vessel_files)
  get_filename_component(_dp_n "${_dp_f}" NAME)
  string(APPEND _dp_conf_text "${DP_INSTALL_ETC_DIR}/vessel/${_dp_n}\n")
endforeach()
file(WRITE "${_dp_conffiles}" "${_dp_conf_text}")
set(_dp_scripts "${PROJECT_SOURCE_DIR}/firmware/programs/deploy/debian")

# /usr/share/doc/dpfw/changelog.gz (Debian policy 12.7, native package): one entry for this
# build, dated with the commit's date so that a rebuild gives the same bytes.
set(_dp_date "Thu, 01 Jan 2026 00:00:00 +0000")
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS "${PROJECT_SOURCE_DIR}/.git")
  execute_process(COMMAND "${GIT_EXECUTABLE}" -C "${PROJECT_SOURCE_DIR}" log -1 --format=%aD
                  OUTPUT_VARIABLE _dp_git_date OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(_dp_git_date)
    set(_dp_date "${_dp_git_date}")
  endif()
endif()
set(_dp_changelog "${PROJECT_BINARY_DIR}/debian/changelog")
file(WRITE "${_dp_changelog}" "dpfw (${PROJECT_VERSION}+${_dp_commit}) bookworm; urgency=medium

  * Built from commit ${_dp_commit} of the DP control firmware repository; the
    project's history is its git log.

 -- DP firmware team <dp-firmware@example.invalid>  ${_dp_date}
")
find_program(DP_GZIP gzip)
if(DP_GZIP)
  execute_process(COMMAND "${DP_GZIP}" -9nf "${_dp_changelog}")
  install(FILES "${_dp_changelog}.gz" DESTINATION "${CMAKE_INSTALL_DATADIR}/doc/dpfw" COMPONENT dpfw)
endif()
install(FILES "${_dp_scripts}/copyright" DESTINATION "${CMAKE_INSTALL_DATADIR}/doc/dpfw" COMPONENT dpfw)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME dpfw)
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}+${_dp_commit}")
set(CPACK_PACKAGE_VENDOR "DP firmware team")
# No CPACK_PACKAGE_DESCRIPTION_SUMMARY: CMake 3.25 would put it before every component's
# description; each package's description starts with its own synopsis instead.
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL dpfw)
set(CPACK_DEBIAN_DPFW_PACKAGE_NAME dpfw)
set(CPACK_DEBIAN_DPFW_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE "${_dp_arch}")
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "DP firmware team <dp-firmware@example.invalid>")
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# The synopsis, then the extended description.
set(CPACK_DEBIAN_DPFW_DESCRIPTION
    "dynamic-positioning control firmware with analytic NMPC\ndpfw holds a ship at a setpoint from its position references, gyros, MRU\nand wind sensor on an NMEA 2000 bus and commands its thrusters on a CAN\ncontrol bus; dpctl is the operator CLI. dpfw runs as the systemd service\ndpfw.service.")
# The C and C++ runtimes of Debian 12 (bookworm), the release the packages are built for.
set(CPACK_DEBIAN_DPFW_PACKAGE_DEPENDS "libc6 (>= 2.36), libgcc-s1 (>= 12), libstdc++6 (>= 12)")
set(CPACK_DEBIAN_DPFW_PACKAGE_CONTROL_EXTRA
    "${_dp_conffiles};${_dp_scripts}/postinst;${_dp_scripts}/prerm;${_dp_scripts}/postrm")
# The operator station's package (issue 18), from host builds (sim_host is not cross-built).
if(TARGET dp-station)
  list(APPEND CPACK_COMPONENTS_ALL station)
  set(CPACK_DEBIAN_STATION_PACKAGE_NAME dp-station)
  set(CPACK_DEBIAN_STATION_FILE_NAME DEB-DEFAULT)
  set(CPACK_DEBIAN_STATION_DESCRIPTION
      "DP operator station: the live DP display in a browser\ndp-station listens on the DP control bus (SocketCAN) and serves the\noperator's display over HTTP: plan view, alerts, commands signed with the\noperator key, trends and replay of bus logs. It runs as dp-station.service.")
  # cpp-httplib (with OpenSSL, zlib, brotli) and libcrypto besides the C and C++ runtimes.
  set(CPACK_DEBIAN_STATION_PACKAGE_DEPENDS
      "libc6 (>= 2.36), libgcc-s1 (>= 12), libstdc++6 (>= 12), libcpp-httplib0.11, libssl3")
  set(_dp_st_conffiles "${PROJECT_BINARY_DIR}/debian/station/conffiles")
  set(_dp_st_conf_text "")
  foreach(_dp_f IN LISTS _dp_vessel_files)
    get_filename_component(_dp_n "${_dp_f}" NAME)
    string(APPEND _dp_st_conf_text "/etc/dp-station/vessel/${_dp_n}\n")
  endforeach()
  file(WRITE "${_dp_st_conffiles}" "${_dp_st_conf_text}")
  set(_dp_st_scripts "${PROJECT_SOURCE_DIR}/sim_host/station/deploy/debian")
  set(CPACK_DEBIAN_STATION_PACKAGE_CONTROL_EXTRA
      "${_dp_st_conffiles};${_dp_st_scripts}/postinst;${_dp_st_scripts}/postrm")
  set(_dp_st_changelog "${PROJECT_BINARY_DIR}/debian/station/changelog")
  file(WRITE "${_dp_st_changelog}" "dp-station (${PROJECT_VERSION}+${_dp_commit}) bookworm; urgency=medium

  * Built from commit ${_dp_commit} of the DP control firmware repository; the
    project's history is its git log.

 -- DP firmware team <dp-firmware@example.invalid>  ${_dp_date}
")
  if(DP_GZIP)
    execute_process(COMMAND "${DP_GZIP}" -9nf "${_dp_st_changelog}")
    install(FILES "${_dp_st_changelog}.gz" DESTINATION "${CMAKE_INSTALL_DATADIR}/doc/dp-station"
            COMPONENT station)
  endif()
endif()
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION TRUE)
set(CPACK_STRIP_FILES TRUE)
include(CPack)
