# Command-line error behaviour of every program (issue 19): a bad number, an unknown option and
# a missing value per program exit with the documented status and name the option and the
# reason on stderr; --help exits 0; valid arguments still get past the parser. Host builds
# only (the programs run as subprocesses); programs not built (DP_BUILD_SIM_HOST=OFF, as in
# the fuzz preset) are left out.
if(CMAKE_CROSSCOMPILING)
  return()
endif()

dp_add_gtest(cli_errors_test
  SOURCES cli_errors_test.cpp
  LABELS unit)
set(_dp_cli_programs dpfw dpctl dpfw_hil_player)
foreach(_dp_prog nmpc-eval nmpc-tune dp-plant dp-sim dp-tune dp-plant-node)
  if(TARGET ${_dp_prog})
    list(APPEND _dp_cli_programs ${_dp_prog})
  endif()
endforeach()
foreach(_dp_prog IN LISTS _dp_cli_programs)
  string(TOUPPER "${_dp_prog}" _dp_def)
  string(REPLACE "-" "_" _dp_def "${_dp_def}")
  list(APPEND _dp_cli_paths DP_CLI_${_dp_def} "$<TARGET_FILE:${_dp_prog}>")
endforeach()
add_dependencies(cli_errors_test ${_dp_cli_programs})
dp_path_definitions(cli_errors_test ${_dp_cli_paths} DP_CLI_SOURCE_DIR "${PROJECT_SOURCE_DIR}")
