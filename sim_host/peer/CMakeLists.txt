# Host-side peer controllers for the comparison of issue 8 (item d): a numerical NMPC of the
# firmware's 3-DOF control model solved by IPOPT (Debian coinor-libipopt-dev, found with
# pkg-config "ipopt"; installed by toolchain/setup-host.sh).
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

add_library(dp_ipopt_peer STATIC ipopt_nmpc.cpp)
target_include_directories(dp_ipopt_peer PUBLIC "${PROJECT_SOURCE_DIR}")
# IPOPT headers are included as system headers (the imported target's include directories).
target_link_libraries(dp_ipopt_peer PUBLIC dp_control PRIVATE PkgConfig::IPOPT dp_warnings)
