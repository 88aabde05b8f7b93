# dp-sim: lock-step SIL runner (host). dp_sil_metrics: the run metrics (unit-tested on analytic
# responses); dp_sil: scenario loader, loops, report.
# Backends: "dpnode" (firmware/app's DpNode with firmware/operator and sim_host/can_node) and
# "core"; the IPOPT controller choices need sim_host/peer (option DP_BUILD_IPOPT_PEER).
find_path(DP_TOMLPLUSPLUS_INCLUDE toml++/toml.h REQUIRED)  # Debian: libtomlplusplus-dev

add_library(dp_sil_metrics STATIC metrics.cpp)
target_include_directories(dp_sil_metrics PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(dp_sil_metrics PUBLIC dp_math PRIVATE dp_warnings)
target_compile_features(dp_sil_metrics PUBLIC cxx_std_20)

add_library(dp_sil STATIC sil_scenario.cpp controller_factory.cpp core_loop.cpp report.cpp
                           station_keeping.cpp bus_fault_channel.cpp)
target_include_directories(dp_sil PUBLIC "${PROJECT_SOURCE_DIR}")
target_include_directories(dp_sil SYSTEM PRIVATE "${DP_TOMLPLUSPLUS_INCLUDE}")
target_link_libraries(dp_sil PUBLIC dp_sil_metrics dp_plant dp_faults dp_control dp_allocation
                      dp_tools_config nlohmann_json::nlohmann_json PRIVATE dp_warnings)
dp_path_definitions(dp_sil DP_SIL_FIRMWARE_CONFIG_DIR "${PROJECT_SOURCE_DIR}/firmware/config")

target_sources(dp_sil PRIVATE dpnode_loop.cpp firmware_default.cpp)
target_link_libraries(dp_sil PUBLIC dp_app_node dp_vessel_default dp_operator dp_plant_node dp_hal_time)
if(DP_BUILD_IPOPT_PEER)
  target_sources(dp_sil PRIVATE peer_adapter.cpp)
  target_link_libraries(dp_sil PUBLIC dp_ipopt_peer)
  target_compile_definitions(dp_sil PUBLIC DP_SIL_HAVE_PEER=1)
endif()

add_executable(dp-sim main.cpp)
target_link_libraries(dp-sim PRIVATE dp_sil dp_host_cli dp_warnings)

# dp-tune: closed-loop tuning sweeps over a scenario set (dpnode backend).
add_executable(dp-tune tune_main.cpp)
target_link_libraries(dp-tune PRIVATE dp_sil dp_host_cli dp_warnings)
