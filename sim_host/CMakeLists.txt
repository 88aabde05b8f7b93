# Host-side plant and SIL tools. Nothing here is built for the target.
find_package(nlohmann_json 3.10 REQUIRED)  # Debian: nlohmann-json3-dev (vessel and thruster data)

foreach(dir plant tools can_node sil peer)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt")
    add_subdirectory(${dir})
  endif()
endforeach()
