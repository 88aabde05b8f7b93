# Native build with the distribution's GCC (Debian 12: GCC 12). Used by the host and asan presets.
set(CMAKE_C_COMPILER gcc)
set(CMAKE_CXX_COMPILER g++)
