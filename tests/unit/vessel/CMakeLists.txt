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
  add_test(NAME vessel.feedforward_current
    COMMAND python3 "${PROJECT_SOURCE_DIR}/sim_host/data/tools/derive_feedforward.py" --check
            "${PROJECT_SOURCE_DIR}/sim_host/data/vessels/paper_ship_76m_6dof.json"
            "${PROJECT_SOURCE_DIR}/firmware/config/vessels/paper_ship_76m/feedforward.json")
  set_tests_properties(vessel.feedforward_current PROPERTIES LABELS unit)
endif()
