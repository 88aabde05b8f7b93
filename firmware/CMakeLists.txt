# Control core. Every compiled target here is defined with dp_firmware_library() so that it
# builds with -fno-exceptions -fno-rtti (checked at configure time, see DpBuildFlags.cmake).
add_subdirectory(common)
add_subdirectory(protocol)
add_subdirectory(app)
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/control/CMakeLists.txt")
  add_subdirectory(control)
endif()
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/estimation/CMakeLists.txt")
  add_subdirectory(estimation)
endif()
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/allocation/CMakeLists.txt")
  add_subdirectory(allocation)
endif()
