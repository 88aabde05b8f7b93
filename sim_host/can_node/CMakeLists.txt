# dp_plant_node: the plant as CAN nodes (sensor PGNs, thruster drives) over abstract buses, with
# its CSV / can-utils logs; dp-plant-node: the HIL plant process on SocketCAN.
find_package(Threads REQUIRED)

add_library(dp_plant_node STATIC plant_node.cpp node_log.cpp)
target_link_libraries(dp_plant_node
  PUBLIC dp_plant dp_faults dp_app_node dp_vessel_default dp_app_io dp_protocol dp_hal_can dp_common Threads::Threads
  PRIVATE dp_warnings)
target_compile_features(dp_plant_node PUBLIC cxx_std_20)

add_executable(dp-plant-node main.cpp bus_fault_injector.cpp)
target_link_libraries(dp-plant-node PRIVATE dp_plant_node dp_hal_can dp_hal_time dp_app_timing dp_host_cli
                      dp_warnings)
install(TARGETS dp-plant-node RUNTIME DESTINATION bin COMPONENT sim)
