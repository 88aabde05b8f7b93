// Load-time validation: the default vessel loads and matches Table 2's horizontal inertia at
// low frequency; bad files are refused with file, field and reason.
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "plant_test_support.hpp"
#include "sim_host/plant/io/json_fields.hpp"
#include "sim_host/plant/sensors/sensor_config.hpp"
#include "sim_host/plant/thrusters/thruster_loader.hpp"
#include "sim_host/plant/vessel/fluid_memory.hpp"
#include "sim_host/plant/vessel/vessel_loader.hpp"

namespace dp::plant {
namespace {

using test::data_path;

const io::Json& vessel_doc() {
  static const io::Json d = io::parse_json_file(data_path(test::kVesselFile));
  return d;
}

void expect_refused(const io::Json& doc, const std::string& field, const std::string& reason) {
  const auto r = parse_vessel(doc, "bad_vessel.json");
  ASSERT_FALSE(r.ok()) << "expected refusal for " << field;
  EXPECT_EQ(r.error().file, "bad_vessel.json");
  EXPECT_EQ(r.error().field, field);
  EXPECT_NE(r.error().reason.find(reason), std::string::npos) << r.error().message();
  EXPECT_NE(r.error().message().find("bad_vessel.json"), std::string::npos);
}

TEST(VesselLoader, DefaultVesselLoads) {
  const auto r = load_vessel(data_path(test::kVesselFile));
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_DOUBLE_EQ(r.value().length_m, 76.2);
  EXPECT_DOUBLE_EQ(r.value().mass_kg, 4.591e6);
}

// Horizontal low-frequency inertia M_RB + A(inf) + memory zero-frequency added mass equals the
// Table 2 M (the derivation's construction, checked here against the firmware's copy).
TEST(VesselLoader, LowFrequencyHorizontalInertiaEqualsTable2) {
  const auto& v = test::default_vessel();
  Matrix6 m_lf = v.mass();
  for (const auto& p : v.fluid_memory) {
    m_lf(p.output_dof, p.input_dof) += memory_low_frequency_added_mass(p);
  }
  const io::Json t2 = io::parse_json_file(test::kTable2File);
  const int h[3] = {kSurge, kSway, kYaw};
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      const double expected = t2["M"][static_cast<std::size_t>(a)][static_cast<std::size_t>(b)];
      EXPECT_NEAR(m_lf(h[a], h[b]), expected, 1e-6 * 3.7454e9) << a << "," << b;
      const double d = t2["D"][static_cast<std::size_t>(a)][static_cast<std::size_t>(b)];
      EXPECT_DOUBLE_EQ(v.linear_damping(h[a], h[b]), d);
    }
  }
}

TEST(VesselLoader, MissingFileIsRefused) {
  const auto r = load_vessel("/nonexistent/vessel.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().file, "/nonexistent/vessel.json");
  EXPECT_NE(r.error().reason.find("cannot open"), std::string::npos);
}

TEST(VesselLoader, MissingFieldIsRefused) {
  io::Json d = vessel_doc();
  d.erase("mass_kg");
  expect_refused(d, "mass_kg", "missing field");
}

TEST(VesselLoader, MissingSourceIsRefused) {
  io::Json d = vessel_doc();
  d["restoring_G"].erase("source");
  expect_refused(d, "restoring_G.source", "missing field");
}

TEST(VesselLoader, WrongTypeIsRefused) {
  io::Json d = vessel_doc();
  d["mass_kg"]["value"] = "4591 t";
  expect_refused(d, "mass_kg.value", "expected a number");
}

TEST(VesselLoader, NegativeMassIsRefused) {
  io::Json d = vessel_doc();
  d["mass_kg"]["value"] = -4.591e6;
  expect_refused(d, "mass_kg.value", "must be positive");
}

TEST(VesselLoader, NonPositiveDefiniteMassMatrixIsRefused) {
  io::Json d = vessel_doc();
  d["added_mass_infinite_frequency_Ainf"]["value"][5][5] = -2.0e9;
  expect_refused(d, "added_mass_infinite_frequency_Ainf.value", "not positive definite");
}

TEST(VesselLoader, WrongMatrixShapeIsRefused) {
  io::Json d = vessel_doc();
  d["linear_damping_D"]["value"].erase(5);
  expect_refused(d, "linear_damping_D.value", "expected a 6x6 matrix");
}

TEST(VesselLoader, NegativeDampingIsRefused) {
  io::Json d = vessel_doc();
  d["linear_damping_D"]["value"][0][0] = -1.0e5;
  expect_refused(d, "linear_damping_D.value", "negative eigenvalue");
}

TEST(VesselLoader, UnstableMemoryModelIsRefused) {
  io::Json d = vessel_doc();
  // Companion form: flipping the sign of the last coefficient puts a pole in the right half-plane.
  auto& a = d["fluid_memory"]["value"][0]["Ar"];
  a[0][3] = -a[0][3].get<double>();
  expect_refused(d, "fluid_memory.value[0].Ar", "unstable memory model");
}

TEST(VesselLoader, MemoryDimensionMismatchIsRefused) {
  io::Json d = vessel_doc();
  d["fluid_memory"]["value"][1]["Br"].erase(0);
  expect_refused(d, "fluid_memory.value[1].Br", "length must equal");
}

TEST(VesselLoader, WrongFormatIsRefused) {
  io::Json d = vessel_doc();
  d["format"] = "something else";
  expect_refused(d, "format", "expected \"dp-plant vessel 1\"");
}

// The one layout file (firmware/config/vessels/paper_ship_76m/thrusters.json, shared with the allocator):
// 7 thrusters in allocator order, mapped field by field; bad entries are refused with the field.
TEST(ThrusterLoader, DefaultLayoutLoadsAndBadEntriesAreRefused) {
  const auto ok = load_thrusters(test::kThrusterFile);
  ASSERT_TRUE(ok.ok()) << ok.error().message();
  const auto& specs = ok.value();
  ASSERT_EQ(specs.size(), 7u);
  const char* ids[] = {"bow_tunnel_1", "bow_tunnel_2", "stern_tunnel_1", "stern_tunnel_2",
                       "bow_azimuth",  "main_port",    "main_starboard"};
  for (std::size_t k = 0; k < specs.size(); ++k) EXPECT_EQ(specs[k].id, ids[k]) << k;
  EXPECT_EQ(specs[0].type, ThrusterType::kTunnel);
  EXPECT_EQ(specs[0].position_m, Vector3(31.0, 0.0, 4.5));
  EXPECT_EQ(specs[0].max_forward_thrust_N, 2.0e5);
  EXPECT_EQ(specs[0].max_reverse_thrust_N, 2.0e5);
  EXPECT_EQ(specs[0].time_constant_s, 2.0);
  EXPECT_EQ(specs[0].thrust_rate_limit_N_s, 4.0e4);
  EXPECT_EQ(specs[4].type, ThrusterType::kAzimuth);
  EXPECT_EQ(specs[4].max_reverse_thrust_N, 0.0);
  EXPECT_NEAR(specs[4].azimuth_slew_rate_rad_s, 12.0 * kRadPerDeg, 1e-15);
  EXPECT_EQ(specs[4].initial_azimuth_rad, 0.0);
  EXPECT_EQ(specs[5].type, ThrusterType::kMainPropeller);
  EXPECT_EQ(specs[5].position_m, Vector3(-34.0, -5.0, 4.5));
  EXPECT_EQ(specs[5].max_forward_thrust_N, 5.5e5);
  EXPECT_EQ(specs[5].max_reverse_thrust_N, 4.5e5);

  const io::Json d = io::parse_json_file(test::kThrusterFile);
  struct Case {
    std::function<void(io::Json&)> edit;
    std::string field, reason;
  };
  const std::vector<Case> cases = {
      {[](io::Json& b) { b["format"] = "dp-plant thrusters 1"; }, "format", "expected"},
      {[](io::Json& b) { b["thrusters"][2]["time_constant_s"]["value"] = 0.0; },
       "thrusters[2].time_constant_s", "must be positive"},
      {[](io::Json& b) { b["thrusters"][0]["type"] = "paddle"; }, "thrusters[0].type",
       "unknown type"},
      {[](io::Json& b) { b["thrusters"][1]["id"] = "bow_tunnel_1"; }, "thrusters[1].id",
       "duplicate"},
      {[](io::Json& b) { b["thrusters"][4].erase("slew_rad_per_s"); },
       "thrusters[4].slew_rad_per_s", "missing field"},
      {[](io::Json& b) { b["thrusters"][3]["z_m"]["source"] = ""; }, "thrusters[3].z_m.source",
       "empty source"},
      {[](io::Json& b) { b["thrusters"][0]["direction_rad"]["value"] = 0.0; },
       "thrusters[0].direction_rad", "along +y"},
      {[](io::Json& b) { b["thrusters"][5]["direction_rad"]["value"] = 0.1; },
       "thrusters[5].direction_rad", "along +x"},
      {[](io::Json& b) { b["thrusters"][4]["min_thrust_N"]["value"] = -1.0; },
       "thrusters[4].min_thrust_N", "azimuth"},
      {[](io::Json& b) { b["thrusters"][6]["min_thrust_N"]["value"] = 1.0; },
       "thrusters[6].min_thrust_N", "contain 0"},
      {[](io::Json& b) { b["thrusters"][6]["rate_N_per_s"]["value"] = "fast"; },
       "thrusters[6].rate_N_per_s.value", "expected a number"},
  };
  for (const auto& c : cases) {
    io::Json bad = d;
    c.edit(bad);
    const auto r = parse_thrusters(bad, "t.json");
    ASSERT_FALSE(r.ok()) << c.field;
    EXPECT_EQ(r.error().file, "t.json");
    EXPECT_EQ(r.error().field, c.field) << r.error().message();
    EXPECT_NE(r.error().reason.find(c.reason), std::string::npos) << r.error().message();
  }
}

TEST(SensorLoader, DefaultSuiteLoadsAndBadEntriesAreRefused) {
  const auto ok = load_sensor_config(data_path("sensors/paper_ship_sensors.json"));
  ASSERT_TRUE(ok.ok()) << ok.error().message();
  EXPECT_EQ(ok.value().gnss.size(), 3u);
  EXPECT_EQ(ok.value().gyro.size(), 3u);
  io::Json d = io::parse_json_file(data_path("sensors/paper_ship_sensors.json"));
  io::Json bad = d;
  bad["gnss"][1]["noise_std_m"] = -0.5;
  auto r = parse_sensor_config(bad, "s.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "gnss[1].noise_std_m");
  bad = d;
  bad["gnss"].push_back(d["gnss"][0]);
  r = parse_sensor_config(bad, "s.json");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().reason.find("at most 3"), std::string::npos);
  bad = d;
  bad["gyro"][0]["rate_hz"] = "fast";
  r = parse_sensor_config(bad, "s.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "gyro[0].rate_hz");
}

}  // namespace
}  // namespace dp::plant
