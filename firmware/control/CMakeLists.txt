# Control core: the paper's analytic NMPC (paper and constrained modes) and the PID baseline
# (dp_control), and the Sec. 4 stability tooling (dp_control_analysis, not needed in flight).
dp_firmware_library(dp_control STATIC
  SOURCES control_model.cpp taylor_weights.cpp output_jet.cpp box_qp3.cpp nmpc_controller.cpp
          pid_controller.cpp)
target_link_libraries(dp_control PUBLIC Eigen3::Eigen dp_common dp_math)

dp_firmware_library(dp_control_analysis STATIC SOURCES stability.cpp)
target_link_libraries(dp_control_analysis PUBLIC dp_control Eigen3::Eigen dp_common)
