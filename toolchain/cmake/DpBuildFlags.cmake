# Compiler flags shared by the project's own targets.
#
# dp_warnings       : warnings as errors for project code (dependencies are included as SYSTEM,
#                     so their headers do not trip them).
# dp_firmware_flags : the firmware rules for firmware/ and hal/: no exceptions, no RTTI, and a
#                     force-included guard header that #errors if either flag is ever missing.
include_guard(GLOBAL)

add_library(dp_warnings INTERFACE)
target_compile_options(dp_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion -Wdouble-promotion
  -Wold-style-cast -Wnon-virtual-dtor -Woverloaded-virtual -Wcast-align -Wnull-dereference
  -Werror)

add_library(dp_firmware_flags INTERFACE)
set(DP_FIRMWARE_REQUIRED_FLAGS -fno-exceptions -fno-rtti)
target_compile_options(dp_firmware_flags INTERFACE
  ${DP_FIRMWARE_REQUIRED_FLAGS}
  -include "${PROJECT_SOURCE_DIR}/hal/base/build_guard.hpp")
target_link_libraries(dp_firmware_flags INTERFACE dp_warnings)

# dp_firmware_library(<name> [STATIC|INTERFACE] SOURCES ...): a library under firmware/ or hal/
# with the firmware flags applied to its own translation units.
function(dp_firmware_library name kind)
  cmake_parse_arguments(ARG "" "" "SOURCES" ${ARGN})
  if(kind STREQUAL "INTERFACE")
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE "${PROJECT_SOURCE_DIR}")
  else()
    add_library(${name} ${kind} ${ARG_SOURCES})
    target_include_directories(${name} PUBLIC "${PROJECT_SOURCE_DIR}")
    target_link_libraries(${name} PRIVATE dp_firmware_flags)
  endif()
  set_property(GLOBAL APPEND PROPERTY DP_FIRMWARE_TARGETS ${name})
  if(NOT kind STREQUAL "INTERFACE")
    if(NOT TARGET dp_firmware_all)
      add_custom_target(dp_firmware_all)
    endif()
    add_dependencies(dp_firmware_all ${name})
  endif()
endfunction()

# dp_firmware_executable(<name> SOURCES ...): a program under firmware/ (dpfw, dpctl) built with the
# firmware flags, like dp_firmware_library(); dp_check_firmware_targets() checks it the same way.
function(dp_firmware_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE dp_firmware_flags)
  set_property(GLOBAL APPEND PROPERTY DP_FIRMWARE_TARGETS ${name})
  if(NOT TARGET dp_firmware_all)
    add_custom_target(dp_firmware_all)
  endif()
  add_dependencies(dp_firmware_all ${name})
endfunction()

function(_dp_collect_targets dir out_var)
  get_property(targets DIRECTORY "${dir}" PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY "${dir}" PROPERTY SUBDIRECTORIES)
  foreach(sub IN LISTS subdirs)
    _dp_collect_targets("${sub}" sub_targets)
    list(APPEND targets ${sub_targets})
  endforeach()
  set(${out_var} ${targets} PARENT_SCOPE)
endfunction()

# Configure-time check: every compiled target defined under the given top-level folders links
# dp_firmware_flags, and dp_firmware_flags still carries both flags.
function(dp_check_firmware_targets)
  get_target_property(opts dp_firmware_flags INTERFACE_COMPILE_OPTIONS)
  foreach(flag IN LISTS DP_FIRMWARE_REQUIRED_FLAGS)
    if(NOT flag IN_LIST opts)
      message(FATAL_ERROR "dp_firmware_flags lost ${flag}: firmware/ and hal/ must build with "
                          "${DP_FIRMWARE_REQUIRED_FLAGS}")
    endif()
  endforeach()
  foreach(top IN LISTS ARGN)
    _dp_collect_targets("${PROJECT_SOURCE_DIR}/${top}" targets)
    foreach(tgt IN LISTS targets)
      get_target_property(type ${tgt} TYPE)
      if(type STREQUAL "INTERFACE_LIBRARY" OR type STREQUAL "UTILITY")
        continue()
      endif()
      get_target_property(libs ${tgt} LINK_LIBRARIES)
      if(NOT "dp_firmware_flags" IN_LIST libs)
        message(FATAL_ERROR "Target '${tgt}' under ${top}/ does not use dp_firmware_flags "
                            "(${DP_FIRMWARE_REQUIRED_FLAGS}); define it with dp_firmware_library() "
                            "or link dp_firmware_flags PRIVATE.")
      endif()
    endforeach()
  endforeach()
endfunction()
