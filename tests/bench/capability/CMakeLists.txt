# Capability analysis speed (label bench): a Level 1 case, one Level 3 run, one Level 3 job.
dp_add_benchmark(capability_benchmark
  SOURCES capability_benchmark.cpp
  LIBS dp_capability)
if(TARGET capability_benchmark)
  dp_path_definitions(capability_benchmark
    DP_CAPABILITY_STUDY_DIR "${PROJECT_SOURCE_DIR}/sim_host/capability/studies")
endif()
