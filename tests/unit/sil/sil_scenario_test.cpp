// SIL scenario files: the paper set loads with the paper's numbers; bad files are refused with
// the field and the reason.
#include "sim_host/sil/sil_scenario.hpp"
#include "firmware/math/angles.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "firmware/vessel/default_vessel.hpp"
#include "tests/support/read_text.hpp"

namespace dp::sil {
namespace {

using dp::test::read_text;

namespace fs = std::filesystem;
constexpr double kDeg = dp::kRadPerDeg;
const std::string kDir = DP_SIL_SCENARIO_DIR;

TEST(SilScenarioTest, PaperSetHasThePaperNumbers) {
  for (const auto& [file, T, cond] : {std::tuple{"paper_T7.5_condition1.toml", 7.5, 1},
                                      std::tuple{"paper_T9_condition1.toml", 9.0, 1},
                                      std::tuple{"paper_T11_condition1.toml", 11.0, 1},
                                      std::tuple{"paper_T9_condition2.toml", 9.0, 2}}) {
    SCOPED_TRACE(file);
    auto r = load_sil_scenario(kDir + "/paper/" + file);
    ASSERT_TRUE(r.ok()) << r.error().message();
    const SilScenario& s = r.value();
    EXPECT_DOUBLE_EQ(s.horizon_s, T);
    EXPECT_EQ(s.condition, cond);
    EXPECT_EQ(s.controller, builtin("nmpc_paper"));
    EXPECT_EQ(s.setpoint_mode, SetpointMode::kRawStep);
    EXPECT_EQ(s.taylor_order, 3);
    EXPECT_DOUBLE_EQ(s.lambda1, 1.0);
    EXPECT_DOUBLE_EQ(s.lambda2, 0.0005);
    EXPECT_DOUBLE_EQ(s.lambda3, 0.0);
    EXPECT_TRUE(s.start.isZero());
    EXPECT_DOUBLE_EQ(s.target[0], 100.0);
    EXPECT_DOUBLE_EQ(s.target[1], 100.0);
    EXPECT_NEAR(s.target[2], 30.0 * kDeg, 1e-15);
    EXPECT_DOUBLE_EQ(s.limits[0], 1.0e6);
    EXPECT_DOUBLE_EQ(s.limits[1], 3.0e5);
    EXPECT_DOUBLE_EQ(s.limits[2], 7.62e6);
    const auto& env = s.plant.plant.environment;
    EXPECT_DOUBLE_EQ(env.wind.mean_speed_m_s, cond == 1 ? 10.0 : 5.0);
    EXPECT_NEAR(env.wind.from_direction_rad, 90.0 * kDeg, 1e-12);
    EXPECT_DOUBLE_EQ(env.sea.spectrum.significant_height_m, cond == 1 ? 3.0 : 1.0);
    EXPECT_NEAR(env.sea.from_direction_rad, 100.0 * kDeg, 1e-12);
    EXPECT_DOUBLE_EQ(env.current.speed_m_s, cond == 1 ? 0.5 : 0.1);
    EXPECT_NEAR(env.current.to_direction_rad, 120.0 * kDeg, 1e-12);
  }
}

class BadScenarioTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("dp_sil_scenario_test_" +
            std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The T = 9 s condition-1 file with `from` replaced by `to` (must occur).
  std::string variant(const std::string& from, const std::string& to) {
    return copy_of("paper/paper_T9_condition1.toml", "environment/condition1.toml", from, to);
  }

  // Scenario `file` (under kDir) in this test's directory, its plant path `plant` (relative to
  // the file) made absolute, and `from` replaced by `to` (must occur).
  std::string copy_of(const std::string& file, const std::string& plant, const std::string& from,
                      const std::string& to) {
    std::string text = read_text(kDir + "/" + file);
    const std::string line = "scenario = \"" + plant + "\"";
    const fs::path abs = (fs::path(kDir + "/" + file).parent_path() / plant).lexically_normal();
    text.replace(text.find(line), line.size(), "scenario = \"" + abs.string() + "\"");
    if (!from.empty()) {
      const auto at = text.find(from);
      EXPECT_NE(at, std::string::npos) << from;
      if (at != std::string::npos) text.replace(at, from.size(), to);
    }
    const fs::path p = dir_ / fs::path(file).filename();
    std::ofstream(p) << text;
    return p.string();
  }

  void expect_refused(const std::string& path, const std::string& field,
                      const std::string& reason_part) {
    SCOPED_TRACE(field);
    auto r = load_sil_scenario(path);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().field, field) << r.error().message();
    EXPECT_NE(r.error().reason.find(reason_part), std::string::npos) << r.error().message();
    EXPECT_NE(r.error().message().find(path), std::string::npos);
    // Every refusal names its line (issue 19): the value's, or the table a missing key is in.
    EXPECT_GT(r.error().line, 0U) << r.error().message();
    EXPECT_NE(r.error().message().find(path + ":" + std::to_string(r.error().line) + ": field '"),
              std::string::npos)
        << r.error().message();
  }

  fs::path dir_;
};

TEST_F(BadScenarioTest, TheUnchangedCopyLoads) {
  auto r = load_sil_scenario(variant("", ""));
  EXPECT_TRUE(r.ok()) << r.error().message();
}

TEST_F(BadScenarioTest, EachBadFieldIsNamedWithTheReason) {
  expect_refused(variant("format = \"dp-sim scenario 1\"", "format = \"dp-sim scenario 2\""),
                 "format", "expected \"dp-sim scenario 1\"");
  expect_refused(variant("kind = \"nmpc_paper\"", "kind = \"lqr\""), "controller.kind",
                 "unknown controller \"lqr\"");
  expect_refused(variant("horizon_s = 9.0", "horizon_s = -9.0"), "controller.horizon_s",
                 "must be positive");
  expect_refused(variant("\nlambda2 = 0.0005", "\nlambda2 = 0.0"), "controller.lambda2",
                 "must be positive");
  expect_refused(variant("taylor_order = 3", "taylor_order = 5"), "controller.taylor_order",
                 "must be 2, 3 or 4");
  expect_refused(variant("horizon_s = 9.0", "horizon_s = \"nine\""), "controller.horizon_s",
                 "expected a number");
  expect_refused(variant("sway_N = 3.0e5", "sway_N = 0.0"), "limits.sway_N", "must be positive");
  expect_refused(variant("yaw_Nm = 7.62e6", "yaw_nm = 7.62e6"), "limits.yaw_nm", "unknown field");
  expect_refused(variant("mode = \"raw_step\"", "mode = \"ramp\""), "setpoint.mode",
                 "unknown mode \"ramp\"");
  expect_refused(variant("heading_deg = 30.0\n", "\n"), "setpoint.heading_deg", "missing field");
  expect_refused(variant("duration_s = 400.0", "duration_s = 0"), "simulation.duration_s",
                 "must be positive");
  expect_refused(variant("control_period_s = 0.1", "control_period_s = 0.125"),
                 "simulation.control_period_s", "whole multiple of the plant step");
  expect_refused(variant("[limits]", "[limitz]"), "limitz", "unknown field");
  expect_refused(variant("condition = 1", "condition = 3"), "study.condition", "must be 0, 1 or 2");
}

TEST_F(BadScenarioTest, PlantFileProblemsAreReportedUnderPlantScenario) {
  expect_refused(variant("/paper/environment/condition1.toml", "/paper/environment/nope.toml"),
                 "plant.scenario", "nope.toml");
  // A plant file with a thrust schedule: the controller drives the thrusters in SIL.
  std::string text = read_text((kDir + "/paper/environment/condition1.toml"));
  const fs::path env = dir_ / "env_with_thrust.toml";
  const std::string base = kDir + "/paper/environment/";
  for (const char* key : {"vessel = \"", "thrusters = \"", "sensors = \""}) {
    const auto at = text.find(key);
    ASSERT_NE(at, std::string::npos);
    text.insert(at + std::string(key).size(), base);
  }
  text +=
      "\n[thrust]\n[[thrust.schedule]]\ntime_s = 0.0\nthrusters = [{ id = \"main_port\", "
      "thrust_N = 1000.0 }]\n";
  std::ofstream(env) << text;
  expect_refused(variant("\"" + base + "condition1.toml\"", "\"" + env.string() + "\""),
                 "plant.scenario", "[thrust] schedule");
}

// The firmware side's vessel package (issue 14): the repository's by default, a scenario's own
// `vessel`, or dp-sim --vessel; a package that does not load, or whose thruster count is not the
// plant's, is refused under "vessel" with the package's own message.
TEST_F(BadScenarioTest, VesselPackageIsTheDefaultOrTheFilesAndIsChecked) {
  auto r = load_sil_scenario(variant("", ""));
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_EQ(r.value().vessel_dir, std::string(dp::vessel::default_vessel_dir()));
  expect_refused(variant("[plant]", "vessel = \"/nonexistent/pkg\"\n[plant]"), "vessel",
                 "vessel package '/nonexistent/pkg': package.json: cannot open the file");
  // A package with one thruster fewer than the plant.
  const fs::path pkg = dir_ / "pkg";
  fs::copy(dp::vessel::default_vessel_dir(), pkg, fs::copy_options::recursive);
  {
    std::ifstream in(pkg / "thrusters.json");
    nlohmann::json d = nlohmann::json::parse(in);
    d["thrusters"].erase(0);  // a bow tunnel: the limits stay attainable
    std::ofstream(pkg / "thrusters.json") << d.dump(1);
  }
  expect_refused(variant("[plant]", "vessel = \"" + pkg.string() + "\"\n[plant]"), "vessel",
                 "the package has 6 thrusters, the plant scenario 7");
  // dp-sim --vessel replaces the file's.
  auto given = load_sil_scenario(variant("", ""), {}, pkg.string());
  ASSERT_FALSE(given.ok());
  EXPECT_EQ(given.error().field, "vessel");
}

TEST_F(BadScenarioTest, GnssRateOverrideAppliesToEveryReceiverAndIsChecked) {
  const std::string plant_line = "/paper/environment/condition1.toml\"";
  auto r = load_sil_scenario(variant(plant_line, plant_line + "\ngnss_rate_hz = 10.0"));
  ASSERT_TRUE(r.ok()) << r.error().message();
  ASSERT_FALSE(r.value().plant.plant.sensors.gnss.empty());
  for (const auto& g : r.value().plant.plant.sensors.gnss) EXPECT_DOUBLE_EQ(g.rate_hz, 10.0);
  expect_refused(variant(plant_line, plant_line + "\ngnss_rate_hz = 0.0"), "plant.gnss_rate_hz",
                 "must be positive");
  expect_refused(variant(plant_line, plant_line + "\ngnss_rate_hz = 1000.0"), "plant.gnss_rate_hz",
                 "at most 100 Hz");
}

TEST_F(BadScenarioTest, TomlSyntaxErrorIsReportedWithLineAndColumn) {
  const fs::path p = dir_ / "broken.toml";
  std::ofstream(p) << "format = \"dp-sim scenario 1\"\nname = \n";
  auto r = load_sil_scenario(p.string());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().reason.find("TOML parse error at line 2"), std::string::npos)
      << r.error().message();
}

TEST_F(BadScenarioTest, OverrideSyntaxErrorIsReportedWithItsColumn) {
  auto r = load_sil_scenario(variant("", ""), {{"controller.axis_horizon_s", "[20, 20,, 10]"}});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "controller.axis_horizon_s");
  EXPECT_NE(r.error().reason.find("override value '[20, 20,, 10]' at column"), std::string::npos)
      << r.error().message();
}

TEST_F(BadScenarioTest, ARefusedOverrideHasNoLineOfTheFile) {
  auto r = load_sil_scenario(variant("", ""), {{"controller.horizon_s", "-1.0"}});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "controller.horizon_s");
  EXPECT_EQ(r.error().line, 0U) << r.error().message();  // the value is the option's, not a line's
}

// Issue 12: no [controller] (or kind = "default") is the firmware's default; its fields replace
// single values of the default's tuning; [limits] may then be left out.
TEST_F(BadScenarioTest, WithoutControllerTheFirmwareDefaultRuns) {
  std::string text = read_text(variant("", ""));
  const auto c0 = text.find("[controller]");
  const auto c1 = text.find("[study]");
  ASSERT_NE(c0, std::string::npos);
  ASSERT_NE(c1, std::string::npos);
  text.erase(c0, c1 - c0);  // drops [controller] and [limits]
  const fs::path p = dir_ / "default.toml";
  std::ofstream(p) << text;
  auto r = load_sil_scenario(p.string());
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_EQ(r.value().controller, ControllerKind::kFirmwareDefault);
  EXPECT_FALSE(r.value().has_limits);
  // A default-kind field given as an override replaces that value only.
  auto o = load_sil_scenario(p.string(), {{"controller.axis_horizon_s", "[20, 20, 10]"}});
  ASSERT_TRUE(o.ok()) << o.error().message();
  EXPECT_EQ(o.value().controller, ControllerKind::kFirmwareDefault);
  EXPECT_TRUE(o.value().given.axis_horizon);
  EXPECT_FALSE(o.value().given.horizon_s);
  EXPECT_EQ(o.value().axis_horizon_s, (Eigen::Vector3d{20.0, 20.0, 10.0}));
  // The default's law and order are not the scenario's to change.
  auto bad = load_sil_scenario(p.string(), {{"controller.taylor_order", "2"}});
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().field, "controller.taylor_order");
  // Another kind still needs its parameters and limits.
  auto pid = load_sil_scenario(p.string(), {{"controller.kind", "\"nmpc_paper\""}});
  ASSERT_FALSE(pid.ok());
  EXPECT_EQ(pid.error().field, "controller.horizon_s");
}

TEST_F(BadScenarioTest, OverridesReplaceFieldsAndBadOnesAreNamed) {
  const std::string path = variant("", "");
  auto r = load_sil_scenario(path, {{"controller.horizon_s", "12.5"},
                                    {"estimator.wind_feedforward_time_constant_s", "7"},
                                    {"model_error.added_mass_factor", "1.25"},
                                    {"plant.environment_rotation_deg", "90"}});
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_DOUBLE_EQ(r.value().horizon_s, 12.5);
  ASSERT_TRUE(r.value().estimator.wind_feedforward_time_constant_s.has_value());
  EXPECT_DOUBLE_EQ(*r.value().estimator.wind_feedforward_time_constant_s, 7.0);
  EXPECT_DOUBLE_EQ(r.value().model_error.added_mass_factor, 1.25);
  auto plain = load_sil_scenario(path);
  ASSERT_TRUE(plain.ok());
  EXPECT_NEAR(r.value().plant.plant.environment.wind.from_direction_rad -
                  plain.value().plant.plant.environment.wind.from_direction_rad,
              kDeg * 90.0, 1e-12);
  auto bad_value = load_sil_scenario(path, {{"controller.horizon_s", "12abc"}});
  ASSERT_FALSE(bad_value.ok());
  EXPECT_EQ(bad_value.error().field, "controller.horizon_s");
  auto bad_key = load_sil_scenario(path, {{"horizon_s", "12"}});
  ASSERT_FALSE(bad_key.ok());
  EXPECT_NE(bad_key.error().reason.find("table.key"), std::string::npos);
  auto unknown = load_sil_scenario(path, {{"estimator.k5", "1"}});
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.error().field, "estimator.k5");
  auto factor = load_sil_scenario(path, {{"model_error.damping_factor", "3"}});
  ASSERT_FALSE(factor.ok());
  EXPECT_EQ(factor.error().field, "model_error.damping_factor");
  auto exponent = load_sil_scenario(path, {{"estimator.slow_fix_gain_exponent", "1.5"}});
  ASSERT_FALSE(exponent.ok());
  EXPECT_EQ(exponent.error().field, "estimator.slow_fix_gain_exponent");
  auto w0 = load_sil_scenario(path, {{"estimator.wave_frequency_rad_s", "[0.74, 0.74, 0.6]"}});
  ASSERT_TRUE(w0.ok()) << w0.error().message();
  ASSERT_TRUE(w0.value().estimator.wave_frequency_rad_s.has_value());
  EXPECT_DOUBLE_EQ((*w0.value().estimator.wave_frequency_rad_s)[2], 0.6);
  auto bad_w0 = load_sil_scenario(path, {{"estimator.wave_frequency_rad_s", "[0.7, 0.0, 0.7]"}});
  ASSERT_FALSE(bad_w0.ok());
  EXPECT_EQ(bad_w0.error().field, "estimator.wave_frequency_rad_s");
}

}  // namespace
// Issue 13: a redundant pair's control bus split names the far side's drives by the plant's ids.
TEST_F(BadScenarioTest, AControlBusSplitNamesItsDrivesByThePlantsIds) {
  auto split = [&](const std::string& from, const std::string& to) {
    return copy_of("redundancy/pair_control_bus_split_standby.toml",
                   "../paper/environment/condition2.toml", from, to);
  };
  auto r = load_sil_scenario(split("", ""));
  ASSERT_TRUE(r.ok()) << r.error().message();
  ASSERT_EQ(r.value().controller_events.size(), 1U);
  const SilScenario::ControllerEvent& e = r.value().controller_events[0];
  EXPECT_EQ(e.kind, SilScenario::ControllerEvent::Kind::kControlBusSplit);
  EXPECT_EQ(e.instance, 1U);
  EXPECT_EQ(e.far_thruster_mask, 0b1001100U);  // stern tunnels 1, 2 (2, 3), main starboard (6)
  const std::string ids =
      "far_thrusters = [\"stern_tunnel_1\", \"stern_tunnel_2\", \"main_starboard\"]";
  expect_refused(split(ids, "far_thrusters = [\"stern_tunnel_9\"]"),
                 "redundancy.event[0].far_thrusters", "no thruster \"stern_tunnel_9\"");
  expect_refused(split(ids, "far_thrusters = [3]"), "redundancy.event[0].far_thrusters",
                 "expected an array of thruster ids");
  expect_refused(split("kind = \"control_bus_split\"", "kind = \"control_bus_deaf\""),
                 "redundancy.event[0].far_thrusters", "only for kind \"control_bus_split\"");
}

TEST_F(BadScenarioTest, ThePairsSecondPathIsTheFirmwareDefaultUnlessTurnedOff) {
  auto with = [&](const std::string& from, const std::string& to) {
    return copy_of("redundancy/pair_control_bus_split_standby.toml",
                   "../paper/environment/condition2.toml", from, to);
  };
  auto r = load_sil_scenario(with("", ""));
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_TRUE(r.value().pair_state_on_sensor_bus);
  auto off = load_sil_scenario(with("pair = true", "pair = true\nstate_on_sensor_bus = false"));
  ASSERT_TRUE(off.ok()) << off.error().message();
  EXPECT_FALSE(off.value().pair_state_on_sensor_bus);
  expect_refused(with("pair = true", "pair = true\nstate_on_sensor_bus = 1"),
                 "redundancy.state_on_sensor_bus", "true or false");
  // The two files that measure what the second path settles (firmware/app/README.md).
  auto restarted =
      load_sil_scenario(kDir + "/redundancy/pair_control_bus_split_standby_restarted.toml");
  ASSERT_TRUE(restarted.ok()) << restarted.error().message();
  ASSERT_EQ(restarted.value().controller_events.size(), 2U);
  EXPECT_EQ(restarted.value().controller_events[1].kind, SilScenario::ControllerEvent::Kind::kKill);
  EXPECT_EQ(restarted.value().controller_events[1].duration_s, 5.0);
  auto dies = load_sil_scenario(kDir + "/redundancy/pair_active_dies_with_drives_nodes.toml");
  ASSERT_TRUE(dies.ok()) << dies.error().message();
  ASSERT_EQ(dies.value().controller_events.size(), 1U);
  EXPECT_EQ(dies.value().faults.faults.size(), 3U);
}

}  // namespace dp::sil
