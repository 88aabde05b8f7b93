# dp_version_library(<target>): a firmware library holding dp::build_version() = "<project
# version>+g<commit>[.dirty]" (or "+unknown" outside a git checkout), regenerated at every build
# by a script that rewrites the source only when the text changes (so an unchanged tree
# recompiles nothing, and a new commit recompiles one line). dpfw and dpctl print it
# (--version) and dpfw logs it at start (issue 15).
include_guard(GLOBAL)

function(dp_version_library target)
  set(out "${CMAKE_CURRENT_BINARY_DIR}/dp_version_generated.cpp")
  add_custom_target(${target}_generate
    COMMAND "${CMAKE_COMMAND}" -DOUT=${out} -DVERSION=${PROJECT_VERSION}
            -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P "${PROJECT_SOURCE_DIR}/toolchain/cmake/DpVersionWrite.cmake"
    BYPRODUCTS "${out}"
    COMMENT "dpfw version string"
    VERBATIM)
  dp_firmware_library(${target} STATIC SOURCES "${out}")
  add_dependencies(${target} ${target}_generate)
endfunction()
