# One controller step: analytic NMPC (paper / constrained, orders 2-4) and the PID baseline.
dp_add_benchmark(control_bench SOURCES control_bench.cpp LIBS dp_control)
