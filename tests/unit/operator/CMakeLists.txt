dp_add_gtest(operator_panel_test
  SOURCES operator_panel_test.cpp
  LIBS dp_operator dp_app_io dp_alloc_counter
  LABELS unit)
