# Fuzz targets (libFuzzer entry point LLVMFuzzerTestOneInput) for the code that parses what
# arrives from the buses: the frame decoder, the E2E receiver, the signal codec, the
# authenticated-frame verifier (issue 16) and the NMEA 2000 fast-packet reassembler with the
# PGN 129029 decoder (issue 14).
#   DP_FUZZ=ON (preset fuzz, clang): coverage-guided libFuzzer runs with ASan+UBSan, label fuzz.
#   otherwise (GCC: host, asan presets): the same targets under a fixed-seed random driver,
#   label unit, so every test run (and the sanitizer run) exercises them.
set(DP_FUZZ_SECONDS 20 CACHE STRING "libFuzzer run time per target in the fuzz preset, s")
add_custom_target(dp_fuzz_all)

function(dp_add_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  if(DP_FUZZ)
    add_executable(${name} ${ARG_SOURCES})
    # The libraries are instrumented by the preset's -fsanitize=fuzzer-no-link (coverage
    # guidance reaches the decoder, not only this file); the target links libFuzzer's main.
    target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    set(corpus "${CMAKE_CURRENT_BINARY_DIR}/corpus/${name}")
    file(MAKE_DIRECTORY "${corpus}")
    add_test(NAME fuzz.${name}
      COMMAND ${name} -max_total_time=${DP_FUZZ_SECONDS} -seed=1 -max_len=1024 -print_final_stats=1
              "${corpus}")
    set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 300)
  else()
    add_executable(${name} ${ARG_SOURCES} standalone_driver.cpp)
    add_test(NAME fuzz_smoke.${name} COMMAND ${name} --iterations=20000)
    set_tests_properties(fuzz_smoke.${name} PROPERTIES LABELS unit TIMEOUT 300)
  endif()
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} dp_warnings)
  target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}")
  add_dependencies(dp_fuzz_all ${name})
endfunction()

dp_add_fuzz_target(frame_decoder_fuzz SOURCES frame_decoder_fuzz.cpp LIBS dp_app_io)
dp_add_fuzz_target(e2e_receiver_fuzz SOURCES e2e_receiver_fuzz.cpp LIBS dp_protocol)
dp_add_fuzz_target(signal_codec_fuzz SOURCES signal_codec_fuzz.cpp LIBS dp_protocol)
dp_add_fuzz_target(frame_auth_fuzz SOURCES frame_auth_fuzz.cpp LIBS dp_security)
dp_add_fuzz_target(fast_packet_fuzz SOURCES fast_packet_fuzz.cpp LIBS dp_protocol)
