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
target_link_libraries(dpfw PRIVATE dp_dpfw_config dp_vessel_package dp_version dp_resume_state dp_app_node dp_app_timing
                                   dp_hal_can dp_hal_rt dp_hal_supervision dp_hal_time)
find_package(Threads REQUIRED)
target_link_libraries(dpfw PRIVATE Threads::Threads)

dp_firmware_executable(dpctl SOURCES dpctl_main.cpp)
target_link_libraries(dpctl PRIVATE dp_operator dp_math dp_version dp_hal_can dp_hal_time)

# dpfw holds whatever vessel it is given: the source tree's default package (dp_vessel_default,
# for tests and host tools) must never be linked into it.
get_target_property(_dp_dpfw_libs dpfw LINK_LIBRARIES)
if("dp_vessel_default" IN_LIST _dp_dpfw_libs)
  message(FATAL_ERROR "dpfw must not link dp_vessel_default (firmware/vessel/README.md)")
endif()
