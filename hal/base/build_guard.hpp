// Force-included into every translation unit of firmware/ and hal/ (see
// toolchain/cmake/DpBuildFlags.cmake): the firmware rules are checked by the compiler itself, so a
// target that loses -fno-exceptions or -fno-rtti stops the build instead of silently changing
// the run-time behaviour (unwinding tables, typeinfo, throwing operator new).
#pragma once

#if defined(__cpp_exceptions) || defined(__EXCEPTIONS)
#error "firmware/ and hal/ must be compiled with -fno-exceptions"
#endif

#if defined(__GXX_RTTI) || defined(__cpp_rtti)
#error "firmware/ and hal/ must be compiled with -fno-rtti"
#endif
