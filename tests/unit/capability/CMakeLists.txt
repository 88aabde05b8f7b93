# Capability analysis (sim_host/capability): the DNV table, the plant's mean loads against hand
# calculations, Level 1 against a hand calculation, its sanity properties on both vessels, and
# the study file's refusals.
dp_add_gtest(capability_test
  SOURCES mean_loads_test.cpp level1_test.cpp capability_study_test.cpp load_balance_test.cpp
  LIBS dp_capability
  LABELS unit)
dp_path_definitions(capability_test
  DP_CAPABILITY_STUDY_DIR "${PROJECT_SOURCE_DIR}/sim_host/capability/studies"
  DP_CAPABILITY_TEST_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data"
  DP_PLANT_DATA_DIR "${PROJECT_SOURCE_DIR}/sim_host/data")

# Level 3 campaigns on a small study (data/campaign_small.toml): shards, merge, refusals and the
# verdicts' bounds. The cases share one campaign (SetUpTestSuite, about 10 s of closed-loop
# runs), so the binary is one ctest test, not one per case (each would run the campaign again);
# too slow for the sanitizer build, hence unit_long.
add_executable(capability_campaign_test campaign_test.cpp)
target_link_libraries(capability_campaign_test PRIVATE dp_capability GTest::gtest_main dp_warnings)
target_include_directories(capability_campaign_test PRIVATE "${PROJECT_SOURCE_DIR}")
dp_path_definitions(capability_campaign_test
  DP_CAPABILITY_TEST_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")
add_test(NAME capability_campaign_test COMMAND capability_campaign_test)
set_tests_properties(capability_campaign_test PROPERTIES LABELS unit_long TIMEOUT 600)
