# Host-side plant and SIL tools. Nothing here is installed on the DP control computer; a cross
# build with DP_BUILD_PLANT_NODE builds only the plant process (the arm64 VM closed loop).
if(NOT TARGET nlohmann_json::nlohmann_json)  # a cross build defines it (DpDependencies.cmake)
  find_package(nlohmann_json 3.10 REQUIRED)  # Debian: nlohmann-json3-dev (vessel and thruster data)
endif()

add_subdirectory(plant)
add_subdirectory(faults)
add_subdirectory(can_node)
if(NOT DP_BUILD_SIM_HOST)
  return()
endif()
add_subdirectory(tools)
if(DP_BUILD_IPOPT_PEER)
  add_subdirectory(peer)
endif()
add_subdirectory(sil)
add_subdirectory(capability)
add_subdirectory(station)
