# dpfw (the DP control firmware on two SocketCAN buses) and dpctl (operator CLI). Built with the
# firmware flags (dp_firmware_executable, toolchain/cmake/DpBuildFlags.cmake).

# nlohmann-json (Debian nlohmann-json3-dev, header-only) for the start-up configuration only.
# Only its own folder goes on the include path (a symlink in the build tree), never /usr/include,
# so the aarch64/armhf cross builds keep their sysroot headers (the same idea as Eigen's
# host headers, toolchain/cmake/DpDependencies.cmake).
find_path(DP_NLOHMANN_JSON_INCLUDE_DIR nlohmann/json.hpp
  PATHS /usr/include /usr/local/include NO_CMAKE_FIND_ROOT_PATH
  DOC "directory holding nlohmann/json.hpp (Debian: nlohmann-json3-dev)")
if(NOT DP_NLOHMANN_JSON_INCLUDE_DIR)
  message(FATAL_ERROR "nlohmann/json.hpp not found: run toolchain/setup-host.sh "
                      "(Debian package nlohmann-json3-dev)")
endif()
set(_dp_json_inc "${CMAKE_CURRENT_BINARY_DIR}/nlohmann_include")
file(MAKE_DIRECTORY "${_dp_json_inc}")
file(CREATE_LINK "${DP_NLOHMANN_JSON_INCLUDE_DIR}/nlohmann" "${_dp_json_inc}/nlohmann" SYMBOLIC)

# Start-up configuration (heap allowed: used before the run phase only).
dp_firmware_library(dp_dpfw_config STATIC SOURCES dpfw_config.cpp)
target_include_directories(dp_dpfw_config SYSTEM PRIVATE "${_dp_json_inc}")
target_link_libraries(dp_dpfw_config PUBLIC dp_app_node)

# The supervised restart's state file (POSIX I/O, no heap).
dp_firmware_library(dp_resume_state STATIC SOURCES resume_state.cpp)
target_link_libraries(dp_resume_state PUBLIC dp_math dp_base)

dp_firmware_executable(dpfw SOURCES dpfw_main.cpp)
target_link_libraries(dpfw PRIVATE dp_dpfw_config dp_resume_state dp_app_node dp_app_timing
                                   dp_hal_can dp_hal_rt dp_hal_time)
find_package(Threads REQUIRED)
target_link_libraries(dpfw PRIVATE Threads::Threads)

dp_firmware_executable(dpctl SOURCES dpctl_main.cpp)
target_link_libraries(dpctl PRIVATE dp_operator dp_math dp_hal_can dp_hal_time)
