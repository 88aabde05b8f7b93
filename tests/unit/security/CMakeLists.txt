dp_add_gtest(security_test
  SOURCES siphash_test.cpp frame_auth_test.cpp key_file_test.cpp
  LIBS dp_security
  LABELS unit)
