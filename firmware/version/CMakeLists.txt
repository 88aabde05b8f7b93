# dp::build_version() (issue 15): printed by dpfw --version / dpctl --version, logged at start.
include("${PROJECT_SOURCE_DIR}/toolchain/cmake/DpVersion.cmake")
dp_version_library(dp_version)
