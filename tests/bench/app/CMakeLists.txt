# One full DpNode cycle (decode, estimate, control, allocate, encode) without I/O; goal <= 20 us
# median (issue 6).
dp_add_benchmark(dp_node_benchmark
  SOURCES dp_node_benchmark.cpp
  LIBS dp_app_node dp_vessel_default dp_operator)
