# Host unit tests of firmware/ and hal/ (label unit; label cross in a cross build).
dp_add_gtest(common_test
  SOURCES common/status_test.cpp common/event_counter_test.cpp
  LIBS dp_common
  LABELS unit)

dp_add_gtest(version_test
  SOURCES version/version_fields_test.cpp
  LIBS dp_version
  LABELS unit)

dp_add_gtest(math_test
  SOURCES math/angles_test.cpp
  LIBS dp_math
  LABELS unit)

dp_add_gtest(hal_test
  SOURCES hal/tx_queue_test.cpp hal/clock_test.cpp hal/socketcan_config_test.cpp
          hal/run_phase_allocation_test.cpp hal/memory_bus_test.cpp hal/service_notifier_test.cpp
  LIBS dp_hal_can dp_hal_rt dp_hal_supervision dp_common dp_alloc_counter
  LABELS unit)

# Per-area unit tests (firmware/control, sim_host/plant, ...), each in its own folder.
# Folders that need sim_host (the plant, host tools) are built with it (DP_BUILD_SIM_HOST).
set(_dp_sim_host_test_dirs plant estimation_plant plant_node sil app_plant capability)
foreach(dir protocol security app operator control estimation allocation vessel cli install)
  add_subdirectory(${dir})
endforeach()
if(DP_BUILD_SIM_HOST)
  foreach(dir ${_dp_sim_host_test_dirs})
    add_subdirectory(${dir})
  endforeach()
endif()
if(DP_BUILD_SIM_HOST AND DP_BUILD_IPOPT_PEER)
  add_subdirectory(peer)
endif()
