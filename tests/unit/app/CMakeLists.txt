dp_add_gtest(app_io_test
  SOURCES frame_decoder_test.cpp frame_encoder_test.cpp loop_timer_test.cpp alarm_delay_test.cpp
          address_book_test.cpp
  LIBS dp_app_io dp_app_timing dp_hal_time dp_alloc_counter
  LABELS unit)

# DpNode: modes, loss reactions, reference model, setpoint refusal, 10 000 cycles over MemoryBus
# with a frame player (zero heap allocations, no NaN in any output frame); the built-in controller
# table (every row sets up, steps and runs in DpNode).
dp_add_gtest(app_node_test
  SOURCES dp_node_test.cpp mode_setpoint_test.cpp controller_registry_test.cpp
          wind_check_test.cpp thruster_monitor_test.cpp attitude_check_test.cpp
          alert_manager_test.cpp redundancy_test.cpp bus_load_test.cpp frame_loss_check_test.cpp
  LIBS dp_app_node dp_vessel_default dp_operator dp_alloc_counter
  LABELS unit)

# dpfw's start-up configuration (firmware/programs/dpfw_config.*), only where the programs are
# built (they are part of every build, including the cross builds).
if(TARGET dp_dpfw_config)
  dp_add_gtest(dpfw_config_test
    SOURCES dpfw_config_test.cpp
    LIBS dp_dpfw_config dp_vessel_default
    LABELS unit)
  dp_path_definitions(dpfw_config_test DP_SOURCE_DIR "${PROJECT_SOURCE_DIR}")
  # The sensor registry: a PGN added through a table of the test's own reaches the config
  # reader, the kernel filters and the decoder with no other change (issue 19).
  # dpfw's resume state for a supervised restart (issue 13), the ring its logs go through, and
  # its watchdog pings (issue 15).
  dp_add_gtest(resume_state_test
    SOURCES resume_state_test.cpp record_ring_test.cpp watchdog_pinger_test.cpp
    LIBS dp_resume_state dp_hal_supervision
    LABELS unit)
  dp_add_gtest(sensor_registry_test
    SOURCES sensor_registry_test.cpp
    LIBS dp_dpfw_config dp_vessel_default dp_app_io
    LABELS unit)
endif()
