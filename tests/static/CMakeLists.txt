# Static checks as tests (label static): clang-tidy on firmware/, hal/ and sim_host/, cppcheck on firmware/ and hal/,
# clang-format on firmware/, hal/ and sim_host/; a new finding fails the run.
find_program(DP_CLANG_TIDY clang-tidy REQUIRED)
find_program(DP_CPPCHECK cppcheck REQUIRED)
find_program(DP_CLANG_FORMAT clang-format REQUIRED)

add_test(NAME static.clang_tidy
  COMMAND python3 "${CMAKE_CURRENT_SOURCE_DIR}/run_clang_tidy.py" "${PROJECT_SOURCE_DIR}" "${PROJECT_BINARY_DIR}")
add_test(NAME static.cppcheck
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/run_cppcheck.sh" "${PROJECT_SOURCE_DIR}" "${PROJECT_BINARY_DIR}")
add_test(NAME static.clang_format
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/check_format.sh" "${PROJECT_SOURCE_DIR}")
set_tests_properties(static.clang_tidy static.cppcheck static.clang_format PROPERTIES LABELS static)

# The firmware-flags guards themselves (compile-time #error and configure-time check).
add_test(NAME static.firmware_flags_guard
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/check_firmware_flags.sh" "${PROJECT_SOURCE_DIR}")
set_tests_properties(static.firmware_flags_guard PROPERTIES LABELS static
  ENVIRONMENT "CXX=${CMAKE_CXX_COMPILER}")

# Layering: hal/base <- hal <- firmware (issue 19), and a probe tree that must be refused (one
# offending include or build line per rule), so that the check cannot pass by finding nothing.
add_test(NAME static.layering
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/check_layering.sh" "${PROJECT_SOURCE_DIR}")
add_test(NAME static.layering_probe_refused
  COMMAND bash -c "out=$(\"$0\" \"$1\") && exit 1; echo \"$out\"; [ $(echo \"$out\" | grep -c '^layering:') -eq 5 ]"
          "${CMAKE_CURRENT_SOURCE_DIR}/check_layering.sh" "${CMAKE_CURRENT_SOURCE_DIR}/layering_probe")
set_tests_properties(static.layering static.layering_probe_refused PROPERTIES LABELS static)
