dp_add_gtest(estimation_test
  SOURCES geodesy_test.cpp reference_set_test.cpp models_test.cpp observer_test.cpp
          sensor_fault_test.cpp wind_feedforward_test.cpp heading_kinematics_test.cpp
          catch_up_test.cpp datum_follow_test.cpp
  LIBS dp_estimation dp_vessel_default dp_common
  LABELS unit)
