# Third-party dependencies, all from Debian packages; nothing is downloaded at build time.
include_guard(GLOBAL)

# Eigen 3 (libeigen3-dev): header-only, so the host's copy serves cross builds too.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# CLI11 (libcli11-dev, header-only, CMake config CLI11::CLI11): the command-line parser of the
# host programs (sim_host, host-side test tools; the firmware programs use getopt_long): host
# builds, and the plant process of a cross build (below); nothing of dpfw needs it. dp_host_cli
# adds the shared helpers (sim_host/tools/host_cli.hpp: strict numbers, one error format).
if(NOT CMAKE_CROSSCOMPILING)
  find_package(CLI11 2.1 REQUIRED NO_MODULE)
  add_library(dp_host_cli INTERFACE)
  target_link_libraries(dp_host_cli INTERFACE CLI11::CLI11)
  target_include_directories(dp_host_cli INTERFACE "${PROJECT_SOURCE_DIR}")
elseif(DP_BUILD_PLANT_NODE)
  # The cross-built plant process needs three header-only host libraries (Debian's
  # nlohmann-json3-dev, libtomlplusplus-dev and libcli11-dev install architecture-independent
  # headers in /usr/include). Their folders are linked into one include root in the build tree:
  # -isystem /usr/include would put the host's C library headers ahead of the target's.
  set(_dp_host_headers "${CMAKE_BINARY_DIR}/_host_headers")
  file(MAKE_DIRECTORY "${_dp_host_headers}")
  foreach(_dp_dir nlohmann toml++ CLI)
    if(NOT EXISTS "/usr/include/${_dp_dir}")
      message(FATAL_ERROR "/usr/include/${_dp_dir} not found: run toolchain/setup-host.sh")
    endif()
    file(CREATE_LINK "/usr/include/${_dp_dir}" "${_dp_host_headers}/${_dp_dir}" SYMBOLIC)
  endforeach()
  add_library(nlohmann_json::nlohmann_json INTERFACE IMPORTED GLOBAL)
  set_target_properties(nlohmann_json::nlohmann_json PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${_dp_host_headers}")
  set(DP_TOMLPLUSPLUS_INCLUDE "${_dp_host_headers}" CACHE PATH "toml++ headers (host, linked)" FORCE)
  add_library(dp_host_cli INTERFACE)
  target_include_directories(dp_host_cli SYSTEM INTERFACE "${_dp_host_headers}")
  target_include_directories(dp_host_cli INTERFACE "${PROJECT_SOURCE_DIR}")
endif()

if(DP_BUILD_TESTS)
  if(CMAKE_CROSSCOMPILING)
    # Debian ships GoogleTest sources in /usr/src/googletest (package googletest); build them for
    # the target so the cross unit tests run under qemu-user.
    set(DP_GTEST_SOURCE_DIR "/usr/src/googletest" CACHE PATH "GoogleTest sources (Debian: googletest)")
    if(NOT EXISTS "${DP_GTEST_SOURCE_DIR}/CMakeLists.txt")
      message(FATAL_ERROR "GoogleTest sources not found in ${DP_GTEST_SOURCE_DIR}; "
                          "run toolchain/setup-host.sh (Debian package googletest)")
    endif()
    set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
    set(BUILD_GMOCK ON CACHE BOOL "" FORCE)
    add_subdirectory("${DP_GTEST_SOURCE_DIR}" "${CMAKE_BINARY_DIR}/_deps/googletest" EXCLUDE_FROM_ALL SYSTEM)
    # googletest >= 1.11 defines the GTest::gtest, GTest::gtest_main and GTest::gmock aliases.
  else()
    find_package(GTest 1.10 REQUIRED)
  endif()
  include(GoogleTest)
endif()

if(DP_BUILD_BENCH)
  find_package(benchmark 1.5 REQUIRED)
endif()
