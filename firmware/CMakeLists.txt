# Control core. Every compiled target here is defined with dp_firmware_library() so that it
# builds with -fno-exceptions -fno-rtti (checked at configure time, see DpBuildFlags.cmake).
add_subdirectory(common)
add_subdirectory(protocol)
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/control/CMakeLists.txt")
  add_subdirectory(control)
endif()
