# State estimation (firmware rules: dp_firmware_library). Its configuration (observer tuning,
# references, lever arms, datum, feed-forward data) comes from the vessel package at start
# (firmware/vessel/); nothing vessel-specific is compiled in.
dp_firmware_library(dp_estimation STATIC
  SOURCES geodesy.cpp reference_set.cpp passive_observer.cpp fluid_memory.cpp wind_model.cpp
          estimator.cpp)
target_link_libraries(dp_estimation PUBLIC Eigen3::Eigen dp_common dp_math)
