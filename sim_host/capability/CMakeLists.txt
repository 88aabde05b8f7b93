# dp-capability: DP capability analysis (README.md). dp_capability: the study file, the DNV
# Level 1 table, the Level 1 analysis on the plant's mean loads and the firmware's allocator.
find_path(DP_TOMLPLUSPLUS_INCLUDE toml++/toml.h REQUIRED)  # Debian: libtomlplusplus-dev

add_library(dp_capability STATIC dp_number_table.cpp capability_study.cpp study_inputs.cpp
                                 level1.cpp level1_report.cpp level3.cpp campaign.cpp)
target_include_directories(dp_capability PUBLIC "${PROJECT_SOURCE_DIR}")
target_include_directories(dp_capability SYSTEM PRIVATE "${DP_TOMLPLUSPLUS_INCLUDE}")
target_link_libraries(dp_capability PUBLIC dp_plant dp_allocation dp_vessel_package dp_sil
                      PRIVATE dp_warnings)
target_compile_features(dp_capability PUBLIC cxx_std_20)

add_executable(dp-capability main.cpp)
target_link_libraries(dp-capability PRIVATE dp_capability dp_host_cli dp_warnings)
