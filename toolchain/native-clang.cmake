# Native build with Debian's clang 14 (package clang-14 + libclang-rt-14-dev). Used by the fuzz
# preset: libFuzzer ships with clang, not with GCC.
set(CMAKE_C_COMPILER clang-14)
set(CMAKE_CXX_COMPILER clang++-14)
