# Host unit tests of firmware/ and hal/ (label unit; label cross in a cross build).
dp_add_gtest(common_test
  SOURCES common/status_test.cpp common/event_counter_test.cpp
  LIBS dp_common
  LABELS unit)

dp_add_gtest(hal_test
  SOURCES hal/tx_queue_test.cpp hal/clock_test.cpp hal/socketcan_config_test.cpp
          hal/run_phase_allocation_test.cpp hal/memory_bus_test.cpp
  LIBS dp_hal_can dp_hal_rt dp_common dp_alloc_counter
  LABELS unit)

# Per-area unit tests (firmware/control, sim_host/plant, ...), each in its own folder.
foreach(dir protocol app control plant estimation allocation estimation_plant)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt")
    if((dir STREQUAL "plant" OR dir STREQUAL "estimation_plant") AND NOT DP_BUILD_SIM_HOST)
      continue()
    endif()
    add_subdirectory(${dir})
  endif()
endforeach()
