# dp-station: the operator station (issue 18): control bus or bus log in, the live DP display
# out over HTTP. Host program; not in dpfw. cpp-httplib (Debian libcpp-httplib-dev, built with
# OpenSSL, zlib and brotli: its pkg-config flags must be used as given), OpenSSL for PBKDF2.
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
install(TARGETS dp-station RUNTIME DESTINATION bin COMPONENT sim)
