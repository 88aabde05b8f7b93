# Issue 16's attacker on real vcan: dp-rogue (a node without keys that knows the protocol), run
# against dpfw and dp-plant-node in the closed loop (closed_loop_guest.sh --attacks).
add_executable(dp-rogue dp_rogue.cpp)
target_link_libraries(dp-rogue PRIVATE dp_protocol dp_hal_can dp_hal_time dp_warnings)
target_include_directories(dp-rogue PRIVATE "${PROJECT_SOURCE_DIR}")
