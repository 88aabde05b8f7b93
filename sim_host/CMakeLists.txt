# Host-side plant and SIL tools. Nothing here is built for the target.
find_package(nlohmann_json 3.10 REQUIRED)  # Debian: nlohmann-json3-dev (vessel and thruster data)

add_subdirectory(plant)
add_subdirectory(tools)
add_subdirectory(faults)
add_subdirectory(can_node)
if(DP_BUILD_IPOPT_PEER)
  add_subdirectory(peer)
endif()
add_subdirectory(sil)
add_subdirectory(capability)
add_subdirectory(station)
