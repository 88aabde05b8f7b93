// The vessel package loader (firmware/vessel/, issue 14): the repository's package loads into a
// node that runs; every kind of bad input is refused with the file, the field and the reason,
// and leaves the node as it was.
#include "firmware/vessel/vessel_package.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "firmware/vessel/default_vessel.hpp"

namespace dp::vessel {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A copy of the repository's package in a fresh directory, to be spoiled one file at a time.
class PackageCopy {
 public:
  PackageCopy() {
    dir_ = fs::path(testing::TempDir()) /
           ("vessel_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++));
    fs::remove_all(dir_);
    fs::copy(default_vessel_dir(), dir_, fs::copy_options::recursive);
  }
  PackageCopy(const PackageCopy&) = delete;
  PackageCopy& operator=(const PackageCopy&) = delete;
  ~PackageCopy() { fs::remove_all(dir_); }

  [[nodiscard]] std::string dir() const { return dir_.string(); }

  /// Parses FILE, lets `change` edit it, writes it back.
  void edit(const std::string& file, const std::function<void(json&)>& change) const {
    std::ifstream in(dir_ / file);
    json doc = json::parse(in);
    change(doc);
    std::ofstream out(dir_ / file);
    out << doc.dump(1);
  }

  void write(const std::string& file, const std::string& text) const {
    std::ofstream out(dir_ / file);
    out << text;
  }

  void remove(const std::string& file) const { fs::remove(dir_ / file); }

 private:
  static inline int counter_ = 0;
  fs::path dir_;
};

struct Loaded {
  Status status{Status::kOk};
  std::string error;
  app::DpNodeConfig node;
  VesselIdentity identity;
};

Loaded load(const std::string& dir) {
  Loaded r;
  EXPECT_EQ(app::default_node_settings(r.node), Status::kOk);
  PackageError e{};
  r.status = load_vessel_package(dir.c_str(), r.node, r.identity, e);
  r.error = e.data();
  return r;
}

TEST(VesselPackageTest, TheRepositoryPackageLoadsAndTheNodeAcceptsIt) {
  const Loaded r = load(default_vessel_dir());
  ASSERT_EQ(r.status, Status::kOk) << r.error;
  EXPECT_STREQ(r.identity.name.data(), "paper_ship_76m");
  EXPECT_EQ(r.identity.thruster_count, 7U);
  EXPECT_DOUBLE_EQ(r.identity.length_overall_m, 76.2);
  // Table 2 control model, the observer runs the same one.
  EXPECT_DOUBLE_EQ(r.node.model_mass(0, 0), 5.3122e6);
  EXPECT_DOUBLE_EQ(r.node.model_damping(1, 2), -4.3933e6);
  EXPECT_EQ(r.node.estimator.observer.mass, r.node.model_mass);
  EXPECT_EQ(r.node.limits.max_abs, (dp::Vector3{1.0e6, 3.0e5, 7.62e6}));
  EXPECT_EQ(r.node.controller_kind, app::builtin_controller("nmpc_constrained"));
  EXPECT_EQ(r.node.decoder.sources[app::kGnssDevice][2], 12U);
  EXPECT_EQ(r.node.decoder.sources[app::kWindDevice][0], 40U);
  EXPECT_EQ(r.node.decoder.thruster_count, 7U);
  EXPECT_EQ(r.node.estimator.position_count, 3U);
  EXPECT_EQ(r.node.estimator.memory.pair_count, 5U);
  EXPECT_NEAR(r.node.estimator.origin_lat_rad, 60.0 * M_PI / 180.0, 1e-15);
  const char* field = nullptr;
  EXPECT_EQ(app::validate_node_config(r.node, &field), Status::kOk) << field;
}

// Every package in the repository (firmware/config/vessels/*/) loads, and a DpNode accepts it:
// the same firmware for the paper's vessel and the MSS supply vessel (issue 14).
TEST(VesselPackageTest, EveryRepositoryPackageLoads) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(fs::path(default_vessel_dir()).parent_path())) {
    if (!fs::exists(e.path() / "package.json")) {
      continue;
    }
    const Loaded r = load(e.path().string());
    ASSERT_EQ(r.status, Status::kOk) << r.error;
    EXPECT_EQ(std::string(r.identity.name.data()), e.path().filename().string())
        << "package.json name is the folder's name";
    const char* field = nullptr;
    EXPECT_EQ(app::validate_node_config(r.node, &field), Status::kOk) << field;
    names.push_back(r.identity.name.data());
  }
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"mss_supply_82m", "paper_ship_76m"}));
}

// Each spoiled package: the status, and what the message must name (file, field, reason).
struct BadCase {
  const char* name;
  std::function<void(const PackageCopy&)> spoil;
  Status status;
  std::vector<std::string> message;
};

std::vector<BadCase> bad_cases() {
  std::vector<BadCase> v;
  v.push_back({"missing_file",
               [](const PackageCopy& p) { p.remove("feedforward.json"); },
               Status::kIoError,
               {"feedforward.json: cannot open the file"}});
  v.push_back({"not_json",
               [](const PackageCopy& p) { p.write("sensors.json", "{ \"gnss"); },
               Status::kInvalidArgument,
               {"sensors.json: not valid JSON"}});
  v.push_back({"wrong_format",
               [](const PackageCopy& p) {
                 p.edit("package.json", [](json& d) { d["format"] = "dp vessel package 9"; });
               },
               Status::kInvalidArgument,
               {"package.json: field 'format'", "expected 'dp vessel"}});
  v.push_back({"unknown_field",
               [](const PackageCopy& p) {
                 p.edit("estimation.json", [](json& d) { d["position_sigma"] = 0.5; });
               },
               Status::kInvalidArgument,
               {"estimation.json: field 'position_sigma': unknown field"}});
  v.push_back({"heading_kinematics_damping_out_of_range",
               [](const PackageCopy& p) {
                 p.edit("estimation.json",
                        [](json& d) { d["heading_kinematics_damping"]["value"] = 0.1; });
               },
               Status::kInvalidArgument,
               {"estimation.json: field 'heading_kinematics_damping'"}});
  v.push_back({"unknown_thruster_field",
               [](const PackageCopy& p) {
                 p.edit("thrusters.json", [](json& d) { d["thrusters"][1]["x_ft"] = 90; });
               },
               Status::kInvalidArgument,
               {"thrusters.json: field 'thrusters[1].x_ft': unknown field"}});
  v.push_back({"missing_field",
               [](const PackageCopy& p) {
                 p.edit("thrusters.json", [](json& d) { d["thrusters"][0].erase("rate_N_per_s"); });
               },
               Status::kInvalidArgument,
               {"thrusters.json: field 'thrusters[0].rate_N_per_s': missing"}});
  v.push_back({"negative_mass",
               [](const PackageCopy& p) {
                 p.edit("control_model.json", [](json& d) { d["mass_kg"] = -4.591e6; });
               },
               Status::kInvalidArgument,
               {"control_model.json: field 'mass_kg': the mass must be > 0"}});
  v.push_back({"mass_matrix_not_positive_definite",
               [](const PackageCopy& p) {
                 p.edit("control_model.json", [](json& d) { d["M"][2][2] = -3.7454e9; });
               },
               Status::kInvalidArgument,
               {"control_model.json: field 'M'", "positive definite"}});
  v.push_back({"mass_matrix_not_symmetric",
               [](const PackageCopy& p) {
                 p.edit("control_model.json", [](json& d) { d["M"][1][2] = 1.0e6; });
               },
               Status::kInvalidArgument,
               {"control_model.json: field 'M'", "symmetric"}});
  v.push_back({"damping_not_dissipative",
               [](const PackageCopy& p) {
                 p.edit("control_model.json", [](json& d) { d["D"][0][0] = -5.0e4; });
               },
               Status::kInvalidArgument,
               {"control_model.json: field 'D'", "dissipative"}});
  v.push_back({"thruster_outside_the_hull",
               [](const PackageCopy& p) {
                 p.edit("thrusters.json",
                        [](json& d) { d["thrusters"][0]["x_m"]["value"] = 45.0; });
               },
               Status::kInvalidArgument,
               {"thrusters.json: field 'thrusters[0].x_m'", "outside the hull", "76.2"}});
  v.push_back({"antenna_outside_the_hull",
               [](const PackageCopy& p) {
                 p.edit("estimation.json",
                        [](json& d) { d["position_lever_arm_m"]["value"][2][1] = 12.0; });
               },
               Status::kInvalidArgument,
               {"estimation.json: field 'position_lever_arm_m[2]'", "outside the hull"}});
  v.push_back({"limit_above_what_the_layout_can_produce",
               [](const PackageCopy& p) {
                 p.edit("controller.json",
                        [](json& d) { d["generalized_force_limits"]["sway_N"] = 2.0e6; });
               },
               Status::kInvalidArgument,
               {"controller.json: field 'generalized_force_limits.sway_N'",
                "is more than the thruster layout can produce on that axis"}});
  // Below the sum of every unit's best (35.7 MN m) but above what the allocator reaches with
  // zero surge and sway (about 28.4 MN m: 3e7 leaves a 5 % residual).
  v.push_back({"limit_the_allocator_cannot_reach",
               [](const PackageCopy& p) {
                 p.edit("controller.json",
                        [](json& d) { d["generalized_force_limits"]["yaw_Nm"] = 3.0e7; });
               },
               Status::kInvalidArgument,
               {"controller.json: field 'generalized_force_limits.yaw_Nm'", "relative residual"}});
  v.push_back({"mismatched_sizes_sigma",
               [](const PackageCopy& p) {
                 p.edit("estimation.json", [](json& d) {
                   d["position_sigma_m"]["value"] = json::array({0.5, 0.5});
                 });
               },
               Status::kInvalidArgument,
               {"estimation.json: field 'position_sigma_m'", "expected an array of 3 numbers"}});
  v.push_back({"mismatched_sizes_lever_arms",
               [](const PackageCopy& p) {
                 p.edit("estimation.json",
                        [](json& d) { d["position_lever_arm_m"]["value"].erase(2); });
               },
               Status::kInvalidArgument,
               {"estimation.json: field 'position_lever_arm_m'", "expected 3 rows"}});
  v.push_back({"mismatched_sizes_sensors",
               [](const PackageCopy& p) {
                 p.edit("sensors.json", [](json& d) {
                   d["gnss_sources"]["value"] = json::array({10, 11});
                 });
               },
               Status::kInvalidArgument,
               {"sensors.json: field 'gnss_sources'", "2 addresses, but estimation.json has 3"}});
  v.push_back({"unknown_unit",
               [](const PackageCopy& p) {
                 p.edit("thrusters.json", [](json& d) { d["thrusters"][0]["x_m"]["unit"] = "ft"; });
               },
               Status::kInvalidArgument,
               {"thrusters.json: field 'thrusters[0].x_m'", "unknown unit 'ft' (expected 'm')"}});
  v.push_back({"duplicate_source_address",
               [](const PackageCopy& p) {
                 p.edit("sensors.json", [](json& d) {
                   d["gyro_sources"]["value"] = json::array({20, 21, 20});
                 });
               },
               Status::kInvalidArgument,
               {"sensors.json: field 'gyro_sources'", "source address 20 is units 0 and 2"}});
  // NAMEs (issue 14): one device has one NAME and one address.
  v.push_back({"duplicate_name",
               [](const PackageCopy& p) {
                 p.edit("sensors.json",
                        [](json& d) { d["gnss_names"]["value"][2] = d["gnss_names"]["value"][0]; });
               },
               Status::kInvalidArgument,
               {"sensors.json: field 'gnss_names[0]'", "duplicate NAME: also gnss_names[2]"}});
  v.push_back({"name_not_hex",
               [](const PackageCopy& p) {
                 p.edit("sensors.json",
                        [](json& d) { d["gyro_names"]["value"][1] = "0xC050A001FFC1870"; });
               },
               Status::kInvalidArgument,
               {"sensors.json: field 'gyro_names[1]'", "expected an ISO NAME"}});
  v.push_back({"name_zero",
               [](const PackageCopy& p) {
                 p.edit("sensors.json",
                        [](json& d) { d["mru_name"]["value"] = "0x0000000000000000"; });
               },
               Status::kInvalidArgument,
               {"sensors.json: field 'mru_name'", "is no device's"}});
  v.push_back({"names_count",
               [](const PackageCopy& p) {
                 p.edit("sensors.json", [](json& d) { d["gnss_names"]["value"].erase(2); });
               },
               Status::kInvalidArgument,
               {"sensors.json: field 'gnss_names'", "expected an array of 3 NAMEs"}});
  v.push_back({"one_name_two_addresses",
               [](const PackageCopy& p) {
                 p.edit("sensors.json",
                        [](json& d) { d["wind_name"]["value"] = d["mru_name"]["value"]; });
               },
               Status::kInvalidArgument,
               {"sensors.json: field 'mru_name'",
                "the same NAME as wind_name (one device) at "
                "another address"}});
  v.push_back({"two_names_one_address",
               [](const PackageCopy& p) {
                 p.edit("sensors.json", [](json& d) {
                   d["gyro_sources"]["value"] = json::array({10, 21, 22});
                 });
               },
               Status::kInvalidArgument,
               {"sensors.json: field 'gnss_names[0]'",
                "another NAME than gyro_names[0] at the same address (two devices, one address)"}});
  v.push_back({"duplicate_thruster_id",
               [](const PackageCopy& p) {
                 p.edit("thrusters.json",
                        [](json& d) { d["thrusters"][3]["id"] = "bow_tunnel_1"; });
               },
               Status::kInvalidArgument,
               {"thrusters.json: field 'thrusters[3].id'", "'bow_tunnel_1' is also thrusters[0]"}});
  v.push_back({"unknown_thruster_type",
               [](const PackageCopy& p) {
                 p.edit("thrusters.json",
                        [](json& d) { d["thrusters"][4]["type"] = "voith_schneider"; });
               },
               Status::kInvalidArgument,
               {"thrusters.json: field 'thrusters[4].type'"}});
  v.push_back({"azimuth_without_slew",
               [](const PackageCopy& p) {
                 p.edit("thrusters.json",
                        [](json& d) { d["thrusters"][4]["slew_rad_per_s"]["value"] = 0.0; });
               },
               Status::kInvalidArgument,
               {"thrusters.json: field 'thrusters[4].slew_rad_per_s'", "slew rate > 0"}});
  v.push_back({"memory_pair_out_of_order",
               [](const PackageCopy& p) {
                 p.edit("feedforward.json",
                        [](json& d) { std::swap(d["fluid_memory"][1], d["fluid_memory"][2]); });
               },
               Status::kInvalidArgument,
               {"feedforward.json: field 'fluid_memory[1]'", "expected (2, 2)"}});
  v.push_back({"datum_out_of_range",
               [](const PackageCopy& p) {
                 p.edit("estimation.json", [](json& d) { d["origin_lat_deg"]["value"] = 91.0; });
               },
               Status::kInvalidArgument,
               {"estimation.json: field 'origin_lat_deg'", "-90..90"}});
  v.push_back({"datum_follow_too_short",
               [](const PackageCopy& p) {
                 p.edit("estimation.json", [](json& d) { d["datum_follow_m"]["value"] = 50.0; });
               },
               Status::kInvalidArgument,
               {"estimation.json: field 'datum_follow_m'", "0 (a fixed datum) or at least 100 m"}});
  v.push_back({"datum_follow_beyond_range",
               [](const PackageCopy& p) {
                 p.edit("estimation.json", [](json& d) {
                   d["datum_follow_m"]["value"] = 1500.0;
                   d["position_range_m"]["value"] = 2500.0;
                 });
               },
               Status::kInvalidArgument,
               {"estimation.json: field 'datum_follow_m'", "below half of position_range_m"}});
  v.push_back(
      {"fix_method_unknown",
       [](const PackageCopy& p) {
         p.edit("estimation.json", [](json& d) {
           d["fix_accepted_methods"]["value"] = json::array({"dgnss", "autonomous"});
         });
       },
       Status::kInvalidArgument,
       {"estimation.json: field 'fix_accepted_methods[1]'", "unknown method \"autonomous\""}});
  v.push_back({"fix_nominal_hdop_above_max",
               [](const PackageCopy& p) {
                 p.edit("estimation.json", [](json& d) { d["fix_nominal_hdop"]["value"] = 6.0; });
               },
               Status::kInvalidArgument,
               {"estimation.json: field 'fix_nominal_hdop'", "0.5..fix_max_hdop"}});
  v.push_back({"fix_methods_empty",
               [](const PackageCopy& p) {
                 p.edit("estimation.json",
                        [](json& d) { d["fix_accepted_methods"]["value"] = json::array(); });
               },
               Status::kInvalidArgument,
               {"estimation.json: field 'fix_accepted_methods'", "non-empty array"}});
  v.push_back({"datum_follow_too_long",
               [](const PackageCopy& p) {
                 p.edit("estimation.json", [](json& d) { d["datum_follow_m"]["value"] = 2500.0; });
               },
               Status::kInvalidArgument,
               {"estimation.json: field 'datum_follow_m'", "0..2000"}});
  v.push_back({"not_a_number",
               [](const PackageCopy& p) {
                 p.edit("allocation.json",
                        [](json& d) { d["max_iterations"]["value"] = "thirty"; });
               },
               Status::kInvalidArgument,
               {"allocation.json: field 'max_iterations'", "expected a whole number"}});
  return v;
}

class BadPackage : public testing::TestWithParam<BadCase> {};

TEST_P(BadPackage, IsRefusedNamingFileFieldAndReasonAndTheNodeIsUnchanged) {
  const BadCase& c = GetParam();
  PackageCopy p;
  c.spoil(p);
  app::DpNodeConfig node;
  ASSERT_EQ(app::default_node_settings(node), Status::kOk);
  const app::DpNodeConfig before = node;
  VesselIdentity id;
  PackageError e{};
  EXPECT_EQ(load_vessel_package(p.dir().c_str(), node, id, e), c.status) << e.data();
  const std::string msg = e.data();
  EXPECT_NE(msg.find("vessel package '" + p.dir() + "'"), std::string::npos) << msg;
  for (const std::string& part : c.message) {
    EXPECT_NE(msg.find(part), std::string::npos) << "expected '" << part << "' in: " << msg;
  }
  EXPECT_EQ(node.allocator.thruster_count, before.allocator.thruster_count);
  EXPECT_EQ(node.model_mass, before.model_mass);
  EXPECT_EQ(node.decoder.sources, before.decoder.sources);
}

INSTANTIATE_TEST_SUITE_P(Cases, BadPackage, testing::ValuesIn(bad_cases()),
                         [](const testing::TestParamInfo<BadCase>& i) { return i.param.name; });

// A GNSS compass: one address as a position reference and as a heading sensor (different PGNs,
// as the decoder allows) is not a duplicate; one device, so one NAME for both units.
TEST(VesselPackageTest, OneAddressInTwoDevicesIsAllowed) {
  PackageCopy p;
  p.edit("sensors.json", [](json& d) {
    d["gyro_sources"]["value"] = json::array({10, 21, 22});
    d["gyro_names"]["value"][0] = d["gnss_names"]["value"][0];
  });
  const Loaded r = load(p.dir());
  ASSERT_EQ(r.status, Status::kOk) << r.error;
  EXPECT_EQ(r.node.decoder.sources[app::kGyroDevice][0], 10U);
  EXPECT_EQ(r.node.decoder.sources[app::kGnssDevice][0], 10U);
  EXPECT_EQ(r.node.decoder.names[app::kGyroDevice][0], r.node.decoder.names[app::kGnssDevice][0]);
  EXPECT_NE(r.node.decoder.names[app::kGyroDevice][0], 0U);
}

// Failure groups (issue 13): thrusters that name one switchboard share a group; the rest fail
// alone; an empty name is refused.
TEST(VesselPackageTest, ThrustersOnOneSwitchboardShareAFailureGroup) {
  PackageCopy p;
  p.edit("thrusters.json", [](json& d) {
    for (json& t : d["thrusters"]) {
      t.erase("failure_group");  // the package's own switchboards
    }
    d["thrusters"][0]["failure_group"] = "switchboard A";
    d["thrusters"][2]["failure_group"] = "switchboard B";
    d["thrusters"][3]["failure_group"] = "switchboard A";
  });
  const Loaded r = load(p.dir());
  ASSERT_EQ(r.status, Status::kOk) << r.error;
  const auto& t = r.node.allocator.thrusters;
  EXPECT_EQ(t[0].failure_group, 1U);
  EXPECT_EQ(t[3].failure_group, 1U);
  EXPECT_EQ(t[2].failure_group, 2U);
  EXPECT_EQ(t[1].failure_group, 0U);
  PackageCopy q;
  q.edit("thrusters.json", [](json& d) { d["thrusters"][1]["failure_group"] = ""; });
  const Loaded bad = load(q.dir());
  EXPECT_EQ(bad.status, Status::kInvalidArgument);
  EXPECT_NE(bad.error.find("thrusters[1].failure_group"), std::string::npos) << bad.error;
}

// Each sensor of both packages is bound by its NAME (issue 14), read as written.
TEST(VesselPackageTest, SensorsAreBoundByName) {
  PackageCopy p;
  const Loaded r = load(p.dir());
  ASSERT_EQ(r.status, Status::kOk) << r.error;
  EXPECT_EQ(r.node.decoder.names[app::kGnssDevice][0], 0xC0789100FFC186A1ULL);
  EXPECT_EQ(r.node.decoder.names[app::kWindDevice][0], 0xC0AA8200FFC187CDULL);
  for (std::size_t d = 0U; d < 4U; ++d) {
    for (std::size_t u = 0U; u < app::kMaxSensorUnits; ++u) {
      EXPECT_EQ(r.node.decoder.names[d][u] != 0U, r.node.decoder.sources[d][u] != app::kNoSource)
          << d << "/" << u;
    }
  }
}

TEST(VesselPackageTest, NoDirectoryIsRefused) {
  app::DpNodeConfig node;
  VesselIdentity id;
  PackageError e{};
  EXPECT_EQ(load_vessel_package("", node, id, e), Status::kInvalidArgument);
  EXPECT_NE(std::string(e.data()).find("no package directory"), std::string::npos);
}

// The bound a limit is checked against, by hand for two units: a tunnel gives its larger thrust
// athwartships only, an azimuth its thrust on any axis and times its distance from the CO in yaw.
TEST(VesselPackageTest, LayoutBoundSumsEachUnitsBestDirection) {
  allocation::AllocatorConfig a;
  a.thruster_count = 2U;
  a.thrusters[0].type = allocation::ThrusterType::kTunnel;
  a.thrusters[0].x_m = 30.0;
  a.thrusters[0].direction_rad = M_PI / 2.0;
  a.thrusters[0].min_thrust_N = -100.0;
  a.thrusters[0].max_thrust_N = 200.0;
  a.thrusters[1].type = allocation::ThrusterType::kAzimuth;
  a.thrusters[1].x_m = -30.0;
  a.thrusters[1].y_m = 40.0;
  a.thrusters[1].max_thrust_N = 10.0;
  const dp::Vector3 b = layout_force_bound(a);
  EXPECT_NEAR(b.x(), 0.0 + 10.0, 1e-9);
  EXPECT_NEAR(b.y(), 200.0 + 10.0, 1e-9);
  EXPECT_NEAR(b.z(), 200.0 * 30.0 + 10.0 * 50.0, 1e-9);
}

}  // namespace
}  // namespace dp::vessel
