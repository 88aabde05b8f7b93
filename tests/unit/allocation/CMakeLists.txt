dp_add_gtest(allocation_test
  SOURCES power_qp_test.cpp allocator_test.cpp
  LIBS dp_allocation dp_vessel_default dp_common
  LABELS unit)
