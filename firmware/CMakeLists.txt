# Control core. Every compiled target here is defined with dp_firmware_library() so that it
# builds with -fno-exceptions -fno-rtti (checked at configure time, see DpBuildFlags.cmake).

# nlohmann-json (Debian nlohmann-json3-dev, header-only) for start-up configuration only (dpfw
# --config, the vessel package). Only its own folder goes on the include path (a symlink in the
# build tree), never /usr/include, so the aarch64/armhf cross builds keep their sysroot headers
# (the same idea as Eigen's host headers, toolchain/cmake/DpDependencies.cmake).
find_path(DP_NLOHMANN_JSON_INCLUDE_DIR nlohmann/json.hpp
  PATHS /usr/include /usr/local/include NO_CMAKE_FIND_ROOT_PATH
  DOC "directory holding nlohmann/json.hpp (Debian: nlohmann-json3-dev)")
if(NOT DP_NLOHMANN_JSON_INCLUDE_DIR)
  message(FATAL_ERROR "nlohmann/json.hpp not found: run toolchain/setup-host.sh "
                      "(Debian package nlohmann-json3-dev)")
endif()
set(DP_NLOHMANN_JSON_LINK_DIR "${CMAKE_CURRENT_BINARY_DIR}/nlohmann_include")
file(MAKE_DIRECTORY "${DP_NLOHMANN_JSON_LINK_DIR}")
file(CREATE_LINK "${DP_NLOHMANN_JSON_INCLUDE_DIR}/nlohmann" "${DP_NLOHMANN_JSON_LINK_DIR}/nlohmann" SYMBOLIC)

add_subdirectory(version)   # dp::build_version(), generated at every build
add_subdirectory(common)
add_subdirectory(math)
add_subdirectory(protocol)
add_subdirectory(security)  # authenticated control-bus frames (issue 16)
add_subdirectory(app)
add_subdirectory(control)
add_subdirectory(estimation)
add_subdirectory(allocation)
add_subdirectory(vessel)    # the vessel package loader (start-up)
add_subdirectory(operator)  # the operator-panel codec (dpctl, SIL, HIL)
add_subdirectory(programs)  # dpfw, dpctl
