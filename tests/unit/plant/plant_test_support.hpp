// Shared helpers for the plant unit tests: the default data files (from sim_host/data, the
// thruster layout from firmware/config; never /work/shared) and a plant configuration with no
// environment, thrusters or sensors.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "sim_host/plant/plant.hpp"
#include "sim_host/plant/vessel/vessel_loader.hpp"

namespace dp::plant::test {

inline std::string data_path(const std::string& relative) {
  return std::string(DP_PLANT_DATA_DIR) + "/" + relative;
}

inline const std::string kVesselFile = "vessels/paper_ship_76m_6dof.json";
inline const std::string kShipxFile = "vessels/mss_supply_shipx.json";
inline const std::string kTable2File = DP_PLANT_TABLE2_FILE;
// The thruster layout lives with the firmware (single source for plant and allocator).
inline const std::string kThrusterFile = DP_THRUSTER_LAYOUT_FILE;

// Loaded once per test binary (the file is 0.5 MB; the ASan build parses slowly).
inline const VesselModel& default_vessel() {
  static const VesselModel v = [] {
    auto r = load_vessel(data_path(kVesselFile));
    if (!r.ok()) throw std::runtime_error(r.error().message());
    return std::move(r).value();
  }();
  return v;
}

inline PlantConfig bare_config() {
  PlantConfig c;
  c.vessel = default_vessel();
  c.seed = 7;
  return c;
}

// 0.5 nu^T M nu + 0.5 eta^T G eta (heave, roll, pitch) with the symmetric part of M.
inline double mechanical_energy_J(const Plant& plant) {
  const auto& s = plant.state();
  const Vector6 eta = s.segment<6>(kEtaOffset);
  const Vector6 nu = s.segment<6>(kNuOffset);
  const Matrix6 m = 0.5 * (plant.dynamics().mass() + plant.dynamics().mass().transpose());
  return 0.5 * nu.dot(m * nu) + 0.5 * eta.dot(plant.dynamics().restoring_force(eta));
}

}  // namespace dp::plant::test
