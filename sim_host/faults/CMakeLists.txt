# dp_faults: the fault timeline (one loader for dp-sim and dp-plant-node) and the injector that
# applies it to a plant (issue 13). Host code.
add_library(dp_faults STATIC fault_timeline.cpp fault_injector.cpp)
target_include_directories(dp_faults PUBLIC "${PROJECT_SOURCE_DIR}")
target_include_directories(dp_faults SYSTEM PRIVATE "${DP_TOMLPLUSPLUS_INCLUDE}")
target_link_libraries(dp_faults PUBLIC dp_plant dp_math PRIVATE dp_protocol dp_warnings)
target_compile_features(dp_faults PUBLIC cxx_std_20)
