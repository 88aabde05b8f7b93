# The install tree (issue 15): files, modes, the systemd unit, the installed dpfw with the
# installed vessel package. Host builds only (it runs the installed program).
if(CMAKE_CROSSCOMPILING)
  return()
endif()
add_test(NAME install.tree
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/check_install.sh" "${PROJECT_BINARY_DIR}" "${PROJECT_SOURCE_DIR}")
set_tests_properties(install.tree PROPERTIES LABELS unit)
