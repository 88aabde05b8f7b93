# dp_plant: the 6-DOF vessel plant (host-side; exceptions allowed, status returns at the
# boundary) and its CLI dp-plant.
find_path(DP_TOMLPLUSPLUS_INCLUDE toml++/toml.h REQUIRED)  # Debian: libtomlplusplus-dev

add_library(dp_plant STATIC
  io/json_fields.cpp
  io/toml_fields.cpp
  kinematics/euler_kinematics.cpp
  vessel/fluid_memory.cpp
  vessel/vessel_loader.cpp
  dynamics/vessel_dynamics.cpp
  environment/wave_spectrum.cpp
  environment/wave_field.cpp
  environment/mean_loads.cpp
  environment/wind_field.cpp
  environment/current_field.cpp
  thrusters/thruster.cpp
  thrusters/thruster_loader.cpp
  sensors/flat_earth.cpp
  sensors/sensor_config.cpp
  sensors/sensor_suite.cpp
  scenario/scenario.cpp
  plant.cpp)
target_include_directories(dp_plant PUBLIC "${PROJECT_SOURCE_DIR}")
target_include_directories(dp_plant SYSTEM PRIVATE "${DP_TOMLPLUSPLUS_INCLUDE}")
target_link_libraries(dp_plant PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json dp_math
                      PRIVATE dp_warnings)
target_compile_features(dp_plant PUBLIC cxx_std_20)
# Where the default data files live, for tests and tools (never /work/shared).
set(DP_PLANT_DATA_DIR "${PROJECT_SOURCE_DIR}/sim_host/data" CACHE INTERNAL "")

add_executable(dp-plant cli/main.cpp cli/csv_writer.cpp)
target_link_libraries(dp-plant PRIVATE dp_plant dp_host_cli dp_warnings)
