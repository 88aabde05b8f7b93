# The vessel package loader (issue 14): the repository's package, and every kind of bad input
# refused with file, field and reason (copies of the package spoiled one field at a time).
dp_add_gtest(vessel_package_test
  SOURCES vessel_package_test.cpp
  LIBS dp_vessel_default
  LABELS unit)
target_include_directories(vessel_package_test SYSTEM PRIVATE "${DP_NLOHMANN_JSON_LINK_DIR}")

# The package's feed-forward data are what the tool derives from the plant's hydrodynamic file
# today (sim_host/data/tools/derive_feedforward.py; the number-by-number comparison with what the
# plant loads is tests/unit/estimation_plant/data_agreement_test.cpp).
if(NOT CMAKE_CROSSCOMPILING)
  foreach(_dp_pair "paper_ship_76m:paper_ship_76m_6dof" "mss_supply_82m:mss_supply_82m_6dof")
    string(REPLACE ":" ";" _dp_pair "${_dp_pair}")
    list(GET _dp_pair 0 _dp_pkg)
    list(GET _dp_pair 1 _dp_plant)
    add_test(NAME vessel.feedforward_current.${_dp_pkg}
      COMMAND python3 "${PROJECT_SOURCE_DIR}/sim_host/data/tools/derive_feedforward.py" --check
              "${PROJECT_SOURCE_DIR}/sim_host/data/vessels/${_dp_plant}.json"
              "${PROJECT_SOURCE_DIR}/firmware/config/vessels/${_dp_pkg}/feedforward.json")
    set_tests_properties(vessel.feedforward_current.${_dp_pkg} PROPERTIES LABELS unit)
  endforeach()
endif()
