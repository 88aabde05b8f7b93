add_library(probe_without_flags STATIC probe.cpp)
