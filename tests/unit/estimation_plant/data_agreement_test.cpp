// One source per datum: the plant and the firmware read the same thruster layout (the vessel
// package's thrusters.json); the package's feed-forward data (feedforward.json, written by
// sim_host/data/tools/derive_feedforward.py) equal the plant's hydrodynamic file number for
// number; the package's sensor installation (lever arms, local origin, accuracies) agrees with
// the plant's sensor file.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "firmware/vessel/default_vessel.hpp"
#include "sim_host/plant/sensors/sensor_config.hpp"
#include "sim_host/plant/thrusters/thruster_loader.hpp"
#include "sim_host/plant/vessel/vessel_loader.hpp"

namespace dp::estimation {
namespace {

// Bus index k == allocator index k == plant thruster k, with the same geometry and limits.
TEST(DataAgreement, PlantAndAllocatorShareTheThrusterLayout) {
  allocation::AllocatorConfig a;
  ASSERT_EQ(vessel::default_vessel_allocator_config(a), Status::kOk);
  const auto p = plant::load_thrusters(DP_THRUSTER_LAYOUT_FILE);
  ASSERT_TRUE(p.ok()) << p.error().message();
  ASSERT_EQ(p.value().size(), a.thruster_count);
  for (std::size_t k = 0; k < a.thruster_count; ++k) {
    const auto& f = a.thrusters[k];
    const auto& s = p.value()[k];
    const bool same_type =
        (f.type == allocation::ThrusterType::kTunnel && s.type == plant::ThrusterType::kTunnel) ||
        (f.type == allocation::ThrusterType::kMainPropeller &&
         s.type == plant::ThrusterType::kMainPropeller) ||
        (f.type == allocation::ThrusterType::kAzimuth && s.type == plant::ThrusterType::kAzimuth);
    EXPECT_TRUE(same_type) << k;
    EXPECT_EQ(f.x_m, s.position_m.x()) << k;
    EXPECT_EQ(f.y_m, s.position_m.y()) << k;
    EXPECT_EQ(f.max_thrust_N, s.max_forward_thrust_N) << k;
    EXPECT_EQ(-f.min_thrust_N, s.max_reverse_thrust_N) << k;
    EXPECT_EQ(f.rate_N_per_s, s.thrust_rate_limit_N_s) << k;
    if (s.type == plant::ThrusterType::kAzimuth) {
      EXPECT_EQ(f.slew_rad_per_s, s.azimuth_slew_rate_rad_s) << k;
      EXPECT_EQ(f.direction_rad, s.initial_azimuth_rad) << k;
    }
  }
}

// The estimator's wind and memory models, as dpfw loads them from the package, equal what the
// plant loads from its vessel file: every number (a stale feedforward.json fails here).
TEST(DataAgreement, FeedForwardDataEqualsThePlantVesselFile) {
  EstimatorConfig c;
  ASSERT_EQ(vessel::default_vessel_estimator_config(c), Status::kOk);
  const auto v = plant::load_vessel(DP_VESSEL_FILE);
  ASSERT_TRUE(v.ok()) << v.error().message();
  const auto& w = v.value().wind;
  EXPECT_EQ(c.wind.frontal_area_m2, w.frontal_area_m2);
  EXPECT_EQ(c.wind.lateral_area_m2, w.lateral_area_m2);
  EXPECT_EQ(c.wind.lateral_centroid_x_m, w.lateral_centroid_x_m);
  EXPECT_EQ(c.wind.length_overall_m, w.length_overall_m);
  EXPECT_EQ(c.wind.air_density_kg_m3, w.air_density_kg_m3);
  EXPECT_EQ(c.wind.cd_t, w.cd_transverse);
  EXPECT_EQ(c.wind.cd_l_af_bow, w.cd_longitudinal_bow);
  EXPECT_EQ(c.wind.cd_l_af_stern, w.cd_longitudinal_stern);
  EXPECT_EQ(c.wind.delta, w.delta);
  // Memory pairs straight from the JSON (the plant assembles them into one state space).
  std::ifstream in(DP_VESSEL_FILE);
  const nlohmann::json doc = nlohmann::json::parse(in);
  const int dof6[3] = {1, 2, 6};
  std::size_t found = 0;
  for (const auto& pr : doc["fluid_memory"]["value"]) {
    for (std::size_t m = 0; m < c.memory.pair_count; ++m) {
      const auto& fp = c.memory.pairs[m];
      if (pr["i"].get<int>() != dof6[fp.output_dof] || pr["j"].get<int>() != dof6[fp.input_dof]) {
        continue;
      }
      ++found;
      const std::size_t n = pr["Ar"].size();
      ASSERT_EQ(fp.order, n);
      for (std::size_t i = 0; i < n; ++i) {
        const auto ii = static_cast<Eigen::Index>(i);
        for (std::size_t j = 0; j < n; ++j) {
          EXPECT_EQ(fp.a(ii, static_cast<Eigen::Index>(j)), pr["Ar"][i][j].get<double>());
        }
        EXPECT_EQ(fp.b(ii), pr["Br"][i].get<double>());
        EXPECT_EQ(fp.c(ii), pr["Cr"][i].get<double>());
      }
      EXPECT_EQ(fp.d, pr["Dr"].get<double>());
    }
  }
  EXPECT_EQ(found, c.memory.pair_count);
}

// The package's sensor installation (firmware/config/vessels/paper_ship_76m/estimation.json)
// equals the plant's sensor file: lever arms, local origin = datum, accuracies.
TEST(DataAgreement, EstimatorSensorInstallationEqualsThePlantSensorFile) {
  EstimatorConfig c;
  ASSERT_EQ(vessel::default_vessel_estimator_config(c), Status::kOk);
  const auto s = plant::load_sensor_config(DP_SENSOR_FILE);
  ASSERT_TRUE(s.ok()) << s.error().message();
  ASSERT_EQ(c.position_count, s.value().gnss.size());
  for (std::size_t k = 0; k < c.position_count; ++k) {
    EXPECT_EQ(c.lever_arm_m[k].x(), s.value().gnss[k].lever_arm_m.x()) << k;
    EXPECT_EQ(c.lever_arm_m[k].y(), s.value().gnss[k].lever_arm_m.y()) << k;
    EXPECT_EQ(c.lever_arm_m[k].z(), s.value().gnss[k].lever_arm_m.z()) << k;
    EXPECT_EQ(c.position[k].sigma, s.value().gnss[k].noise_std_m) << k;
  }
  EXPECT_EQ(c.heading_count, s.value().gyro.size());
  EXPECT_NEAR(c.origin_lat_rad, s.value().datum.latitude_deg * kRadPerDeg, 1e-15);
  EXPECT_NEAR(c.origin_lon_rad, s.value().datum.longitude_deg * kRadPerDeg, 1e-15);
}

}  // namespace
}  // namespace dp::estimation
