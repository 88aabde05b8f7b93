# dpfw (the DP control firmware on two SocketCAN buses) and dpctl (operator CLI). Built with the
# firmware flags (dp_firmware_executable, toolchain/cmake/DpBuildFlags.cmake).

# Start-up configuration (heap allowed: used before the run phase only).
dp_firmware_library(dp_dpfw_config STATIC SOURCES dpfw_config.cpp)
target_include_directories(dp_dpfw_config SYSTEM PRIVATE "${DP_NLOHMANN_JSON_LINK_DIR}")
target_link_libraries(dp_dpfw_config PUBLIC dp_app_node)

# The supervised restart's state file (POSIX I/O, no heap).
dp_firmware_library(dp_resume_state STATIC SOURCES resume_state.cpp)
target_link_libraries(dp_resume_state PUBLIC dp_math dp_base)

dp_firmware_executable(dpfw SOURCES dpfw_main.cpp)
target_link_libraries(dpfw PRIVATE dp_security dp_dpfw_config dp_vessel_package dp_version dp_resume_state dp_app_node dp_app_timing
                                   dp_hal_can dp_hal_rt dp_hal_supervision dp_hal_time)
find_package(Threads REQUIRED)
target_link_libraries(dpfw PRIVATE Threads::Threads)

dp_firmware_executable(dpfw-keygen SOURCES dpfw_keygen_main.cpp)
target_link_libraries(dpfw-keygen PRIVATE dp_security)

dp_firmware_executable(dpctl SOURCES dpctl_main.cpp)
target_link_libraries(dpctl PRIVATE dp_security dp_operator dp_estimation dp_math dp_version dp_hal_can dp_hal_time)

# dpfw holds whatever vessel it is given: the source tree's default package (dp_vessel_default,
# for tests and host tools) must never be linked into it.
get_target_property(_dp_dpfw_libs dpfw LINK_LIBRARIES)
if("dp_vessel_default" IN_LIST _dp_dpfw_libs)
  message(FATAL_ERROR "dpfw must not link dp_vessel_default (firmware/vessel/README.md)")
endif()

# Install layout (issue 15; GNUInstallDirs, Debian FHS with CMAKE_INSTALL_PREFIX=/usr):
#   /usr/bin/dpfw, /usr/bin/dpctl
#   /etc/dpfw/dpfw.json                     site configuration (deploy/dpfw.json; a conffile)
#   /etc/dpfw/vessel/                       the installed vessel package (a conffile each;
#                                           DP_INSTALL_VESSEL, default paper_ship_76m)
#   /usr/share/dpfw/vessels/<name>/         every package of the repository
#   /usr/share/dpfw/dp_can.dbc              the bus's frames
#   /usr/lib/systemd/system/dpfw.service    the service (Type=notify, watchdog)
#   /usr/lib/sysusers.d/dpfw.conf           the dpfw user
#   /usr/share/doc/dpfw/                    README.md, firmware/vessel/README.md, examples/
#                                           (systemd-networkd .network files for can0/can1)
# tests/unit/install/check_install.sh checks every file and its mode.
include(GNUInstallDirs)
set(DP_INSTALL_VESSEL "paper_ship_76m" CACHE STRING "vessel package installed as /etc/dpfw/vessel")
# /etc whatever the prefix (the packages install to /usr; the unit names /etc/dpfw/...).
set(DP_INSTALL_ETC_DIR "/etc/dpfw" CACHE PATH "dpfw's configuration directory")
set(_dp_deploy "${CMAKE_CURRENT_SOURCE_DIR}/deploy")
set(_dp_doc "${CMAKE_INSTALL_DATADIR}/doc/dpfw")
install(TARGETS dpfw dpctl dpfw-keygen RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}" COMPONENT dpfw)
# World-readable (the service user reads them; no secret in either), root-owned.
install(FILES "${_dp_deploy}/dpfw.json" DESTINATION "${DP_INSTALL_ETC_DIR}" COMPONENT dpfw)
install(DIRECTORY "${PROJECT_SOURCE_DIR}/firmware/config/vessels/${DP_INSTALL_VESSEL}/"
        DESTINATION "${DP_INSTALL_ETC_DIR}/vessel" COMPONENT dpfw)
# Every package of the repository (a folder with a package.json).
file(GLOB _dp_packages CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/firmware/config/vessels/*/package.json")
foreach(_dp_pkg_json IN LISTS _dp_packages)
  get_filename_component(_dp_pkg "${_dp_pkg_json}" DIRECTORY)
  install(DIRECTORY "${_dp_pkg}" DESTINATION "${CMAKE_INSTALL_DATADIR}/dpfw/vessels" COMPONENT dpfw)
endforeach()
install(FILES "${PROJECT_SOURCE_DIR}/firmware/protocol/dp_can.dbc"
        DESTINATION "${CMAKE_INSTALL_DATADIR}/dpfw" COMPONENT dpfw)
install(FILES "${_dp_deploy}/dpfw.service" DESTINATION "lib/systemd/system" COMPONENT dpfw)
install(FILES "${_dp_deploy}/dpfw.sysusers.conf" DESTINATION "lib/sysusers.d" RENAME dpfw.conf
        COMPONENT dpfw)
install(FILES "${PROJECT_SOURCE_DIR}/README.md" DESTINATION "${_dp_doc}" COMPONENT dpfw)
install(FILES "${PROJECT_SOURCE_DIR}/firmware/vessel/README.md" DESTINATION "${_dp_doc}"
        RENAME vessel-package.md COMPONENT dpfw)
install(FILES "${_dp_deploy}/80-dp-can0.network" "${_dp_deploy}/80-dp-can1.network"
        DESTINATION "${_dp_doc}/examples" COMPONENT dpfw)
