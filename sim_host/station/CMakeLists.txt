# dp-station: the operator station (issue 18): control bus or bus log in, the live DP display
# out over HTTP. Host program; not in dpfw. cpp-httplib (Debian libcpp-httplib-dev, built with
# OpenSSL, zlib and brotli: its pkg-config flags must be used as given), OpenSSL for PBKDF2.
include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(OpenSSL REQUIRED)
find_package(Threads REQUIRED)

set(web_files ${CMAKE_CURRENT_SOURCE_DIR}/web/index.html ${CMAKE_CURRENT_SOURCE_DIR}/web/station.js
              ${CMAKE_CURRENT_SOURCE_DIR}/web/station.css)
set(web_cpp ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp)
add_custom_command(
  OUTPUT ${web_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUT=${web_cpp} -DWEB_DIR=${CMAKE_CURRENT_SOURCE_DIR}/web -P
          ${CMAKE_CURRENT_SOURCE_DIR}/embed_web.cmake
  DEPENDS ${web_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_web.cmake
  COMMENT "Embedding the operator station's page")

add_library(dp_station STATIC bus_log.cpp replay_bus.cpp vessel_view.cpp station.cpp
                              operator_login.cpp station_server.cpp ${web_cpp})
target_link_libraries(dp_station
  PUBLIC dp_operator dp_vessel_package dp_app_node dp_protocol dp_hal_can nlohmann_json::nlohmann_json
         PkgConfig::HTTPLIB OpenSSL::Crypto Threads::Threads
  PRIVATE dp_warnings)
target_compile_features(dp_station PUBLIC cxx_std_20)

add_executable(dp-station main.cpp)
target_link_libraries(dp-station PRIVATE dp_station dp_hal_can dp_hal_time dp_host_cli dp_warnings)
# The dp-station package (toolchain/cmake/DpPackage.cmake, component station): the program, its
# unit and service user, the vessel package as /etc/dp-station/vessel (the one dpfw installs),
# the README. The users file and the key directory are made by the postinst, once.
set(_dp_st_deploy "${CMAKE_CURRENT_SOURCE_DIR}/deploy")
install(TARGETS dp-station RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}" COMPONENT station)
install(FILES "${_dp_st_deploy}/dp-station.service" DESTINATION "lib/systemd/system"
        COMPONENT station)
install(FILES "${_dp_st_deploy}/dp-station.sysusers.conf" DESTINATION "lib/sysusers.d"
        RENAME dp-station.conf COMPONENT station)
install(DIRECTORY "${PROJECT_SOURCE_DIR}/firmware/config/vessels/${DP_INSTALL_VESSEL}/"
        DESTINATION "/etc/dp-station/vessel" COMPONENT station)
install(FILES "${CMAKE_CURRENT_SOURCE_DIR}/README.md" "${_dp_st_deploy}/debian/copyright"
        DESTINATION "${CMAKE_INSTALL_DATADIR}/doc/dp-station" COMPONENT station)
