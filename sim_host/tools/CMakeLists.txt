# Host tools for the control core: nmpc-eval (probe the law on CSV rows) and nmpc-tune (scan T
# and the lambdas). Both link the firmware control library and read the vessel/controller JSON;
# their options are parsed with CLI11 (dp_host_cli, host_cli.hpp).
add_library(dp_tools_config STATIC control_config.cpp)
target_link_libraries(dp_tools_config PUBLIC dp_control nlohmann_json::nlohmann_json PRIVATE dp_warnings)
target_include_directories(dp_tools_config PUBLIC "${PROJECT_SOURCE_DIR}")

# The default files, as absolute paths of this clone (dp_path_definitions: toolchain/cmake/
# DpPaths.cmake), only on the two programs that read them (before, PUBLIC on dp_tools_config,
# they reached every sim_host/sil source and every test linking them).
set(_dp_tool_defaults
  DP_DEFAULT_VESSEL "${PROJECT_SOURCE_DIR}/firmware/config/vessels/paper_ship_76m/control_model.json"
  DP_DEFAULT_NMPC_CONFIG "${PROJECT_SOURCE_DIR}/firmware/config/controllers/nmpc_paper.json"
  DP_DEFAULT_SCENARIO "${CMAKE_CURRENT_SOURCE_DIR}/scenarios/paper_move.json")

add_executable(nmpc-eval nmpc_eval.cpp)
target_link_libraries(nmpc-eval PRIVATE dp_tools_config dp_control dp_host_cli dp_warnings)
dp_path_definitions(nmpc-eval ${_dp_tool_defaults})

add_executable(nmpc-tune nmpc_tune.cpp)
target_link_libraries(nmpc-tune PRIVATE dp_tools_config dp_control_analysis dp_control dp_host_cli dp_warnings)
dp_path_definitions(nmpc-tune ${_dp_tool_defaults})
