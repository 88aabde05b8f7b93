dp_add_gtest(app_io_test
  SOURCES frame_decoder_test.cpp frame_encoder_test.cpp loop_timer_test.cpp
  LIBS dp_app_io dp_app_timing dp_hal_time dp_alloc_counter
  LABELS unit)
