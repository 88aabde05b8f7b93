dp_add_gtest(allocation_test
  SOURCES power_qp_test.cpp allocator_test.cpp
  LIBS dp_allocation dp_common
  LABELS unit)
