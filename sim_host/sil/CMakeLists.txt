# dp-sim: lock-step SIL runner (host). dp_sil_metrics: the run metrics (unit-tested on analytic
# responses); dp_sil: scenario loader, loops, report.
# Backends: "dpnode" needs firmware/app's DpNode (dp_app_node), firmware/operator (dp_operator)
# and sim_host/can_node (dp_plant_node); the IPOPT controller choices need sim_host/peer
# (dp_ipopt_peer). Each is used when its folder is in the tree ("core" always is).
find_path(DP_TOMLPLUSPLUS_INCLUDE toml++/toml.h REQUIRED)  # Debian: libtomlplusplus-dev

add_library(dp_sil_metrics STATIC metrics.cpp)
target_include_directories(dp_sil_metrics PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(dp_sil_metrics PUBLIC dp_math PRIVATE dp_warnings)
target_compile_features(dp_sil_metrics PUBLIC cxx_std_20)

add_library(dp_sil STATIC sil_scenario.cpp controller_factory.cpp core_loop.cpp report.cpp
                           station_keeping.cpp)
target_include_directories(dp_sil PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_include_directories(dp_sil SYSTEM PRIVATE "${DP_TOMLPLUSPLUS_INCLUDE}")
target_link_libraries(dp_sil PUBLIC dp_sil_metrics dp_plant dp_control dp_allocation
                      dp_tools_config nlohmann_json::nlohmann_json PRIVATE dp_warnings)
target_compile_definitions(dp_sil PRIVATE
  DP_SIL_FIRMWARE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/firmware/config")

# Targets of later folders (can_node, peer) are resolved at generate time; test the folders.
if(EXISTS "${PROJECT_SOURCE_DIR}/firmware/app/dp_node.hpp"
   AND EXISTS "${PROJECT_SOURCE_DIR}/firmware/operator/CMakeLists.txt"
   AND EXISTS "${PROJECT_SOURCE_DIR}/sim_host/can_node/CMakeLists.txt")
  target_sources(dp_sil PRIVATE dpnode_loop.cpp firmware_default.cpp)
  target_link_libraries(dp_sil PUBLIC dp_app_node dp_operator dp_plant_node dp_hal_time)
  target_compile_definitions(dp_sil PUBLIC DP_SIL_HAVE_DPNODE=1)
endif()
if(EXISTS "${PROJECT_SOURCE_DIR}/sim_host/peer/CMakeLists.txt")
  target_sources(dp_sil PRIVATE peer_adapter.cpp)
  target_link_libraries(dp_sil PUBLIC dp_ipopt_peer)
  target_compile_definitions(dp_sil PUBLIC DP_SIL_HAVE_PEER=1)
endif()

add_executable(dp-sim main.cpp)
target_link_libraries(dp-sim PRIVATE dp_sil dp_host_cli dp_warnings)

# dp-tune: closed-loop tuning sweeps over a scenario set (needs the dpnode backend).
if(TARGET dp-sim AND EXISTS "${PROJECT_SOURCE_DIR}/firmware/app/dp_node.hpp")
  add_executable(dp-tune tune_main.cpp)
  target_link_libraries(dp-tune PRIVATE dp_sil dp_host_cli dp_warnings)
endif()
