# Thrust allocation (firmware rules: dp_firmware_library). The layout and settings come from the
# vessel package at start (firmware/vessel/, thrusters.json and allocation.json).
dp_firmware_library(dp_allocation STATIC SOURCES power_qp.cpp allocator.cpp)
target_link_libraries(dp_allocation PUBLIC Eigen3::Eigen dp_common dp_math)
