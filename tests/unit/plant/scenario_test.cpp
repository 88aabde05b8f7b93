// Scenario files: the shipped ones load and run; bad ones are refused with file/field/reason.
#include <gtest/gtest.h>

#include <algorithm>

#include <filesystem>
#include <fstream>

#include "plant_test_support.hpp"
#include "sim_host/plant/scenario/scenario.hpp"

namespace dp::plant {
namespace {

TEST(Scenario, ShippedScenariosLoadWithTheirConventions) {
  const auto r = load_scenario(test::data_path("scenarios/paper_condition1_fixed_thrust.toml"));
  ASSERT_TRUE(r.ok()) << r.error().message();
  const auto& s = r.value();
  EXPECT_NEAR(s.plant.environment.wind.from_direction_rad, 90.0 * kRadPerDeg, 1e-12);
  EXPECT_NEAR(s.plant.environment.sea.from_direction_rad, 100.0 * kRadPerDeg, 1e-12);
  EXPECT_NEAR(s.plant.environment.current.to_direction_rad, 120.0 * kRadPerDeg, 1e-12);
  ASSERT_EQ(s.schedule.size(), 2u);
  EXPECT_EQ(schedule_entry_at(s, 299.0).demands[5].thrust_N, 1e5);  // main_port
  EXPECT_EQ(schedule_entry_at(s, 300.0).demands[0].thrust_N, -8e4);
  const auto r2 = load_scenario(test::data_path("scenarios/paper_condition2_calm.toml"));
  ASSERT_TRUE(r2.ok()) << r2.error().message();
}

// Current 0.5 m/s flowing to 120 deg: the drifting vessel's track goes to the south-east.
TEST(Scenario, CurrentDirectionIsWhereItFlowsTo) {
  auto r = load_scenario(test::data_path("scenarios/paper_condition2_calm.toml"));
  ASSERT_TRUE(r.ok());
  PlantConfig c = r.value().plant;
  c.environment.wind.mean_speed_m_s = 0.0;
  c.environment.sea.spectrum.type = WaveSpectrumType::kNone;
  c.environment.current.speed_m_s = 0.5;
  Plant p(c);
  for (int k = 0; k < 600; ++k) ASSERT_TRUE(p.step(1.0).ok);
  EXPECT_LT(p.truth().eta[kSurge], -50.0);  // south
  EXPECT_GT(p.truth().eta[kSway], 100.0);   // east
}

class BadScenario : public ::testing::Test {
 protected:
  std::string write(const std::string& body) {
    const std::string dir = std::filesystem::temp_directory_path().string();
    path_ = dir + "/dp_plant_bad_scenario_" + std::to_string(counter_++) + ".toml";
    std::ofstream(path_) << body;
    return path_;
  }
  void TearDown() override { std::filesystem::remove(path_); }
  std::string header() const {
    const std::string d = test::data_path("");
    return "format = \"dp-plant scenario 1\"\n[files]\nvessel = \"" + d +
           "vessels/paper_ship_76m_6dof.json\"\nthrusters = \"" + test::kThrusterFile +
           "\"\nsensors = \"" + d + "sensors/paper_ship_sensors.json\"\n";
  }
  std::string path_;
  int counter_ = 0;
};

// The 1-based line of the first occurrence of `needle` in text.
std::size_t line_in(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  return 1U + static_cast<std::size_t>(
                  std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
}

TEST_F(BadScenario, MissingWrongTypeAndNonPhysicalAreRefused) {
  // `at`: the text whose line the refusal names (the value, or the table a missing key is in).
  struct Case {
    std::string body, field, reason, at;
  };
  const std::vector<Case> cases = {
      {"[simulation]\nseed = 1\n", "simulation.duration_s", "missing field", "[simulation]"},
      {"[simulation]\nduration_s = \"long\"\nseed = 1\n", "simulation.duration_s",
       "expected a number", "duration_s = \"long\""},
      {"[simulation]\nduration_s = 10\nseed = 1\n[waves]\nspectrum = \"jonswap\"\nhs_m = -1\n"
       "tp_s = 8\nfrom_deg = 0\n",
       "waves.hs_m", "must not be negative", "hs_m = -1"},
      {"[simulation]\nduration_s = 10\nseed = 1\n[wind]\nspeed_m_s = 5\n", "wind.from_deg",
       "missing field", "[wind]"},
      {"[simulation]\nduration_s = 10\nseed = 1\n[thrust]\n[[thrust.schedule]]\ntime_s = 0\n"
       "thrusters = [{ id = \"nope\", thrust_N = 1 }]\n",
       "thrust.schedule[0].thrusters[0].id", "no thruster", "{ id = \"nope\""},
      // A typo is refused, in every table (issue 19), never ignored.
      {"[simulation]\nduration_s = 10\nseed = 1\n[waves]\nspectrum = \"jonswap\"\nhs_m = 1\n"
       "tp_s = 8\nfrom_deg = 0\ngama = 3.3\n",
       "waves.gama", "unknown field", "gama"},
      {"[simulation]\nduration_s = 10\nseed = 1\ntwo_timescale = true\n",
       "simulation.two_timescale", "unknown field", "two_timescale"},
      {"[simulation]\nduration_s = 10\nseed = 1\n[currnet]\nspeed_m_s = 1\n", "currnet",
       "unknown field", "[currnet]"},
      {"[simulation]\nduration_s = 10\nseed = 1\n[thrust]\n[[thrust.schedule]]\ntime_s = 0\n"
       "thrusters = [{ id = \"bow_tunnel_1\", thrust = 1 }]\n",
       "thrust.schedule[0].thrusters[0].thrust", "unknown field", "thrust = 1 }"},
  };
  for (const auto& c : cases) {
    const std::string text = header() + c.body;
    const std::string p = write(text);
    const auto r = load_scenario(p);
    ASSERT_FALSE(r.ok()) << c.field;
    EXPECT_EQ(r.error().file, p);
    EXPECT_EQ(r.error().field, c.field) << r.error().message();
    EXPECT_NE(r.error().reason.find(c.reason), std::string::npos) << r.error().message();
    // Every refusal carries its line (issue 19), in the message as file:line.
    const std::size_t line = line_in(text, c.at);
    EXPECT_EQ(r.error().line, line) << r.error().message();
    EXPECT_EQ(r.error().message().rfind(p + ":" + std::to_string(line) + ": field '", 0), 0U)
        << r.error().message();
  }
}

TEST_F(BadScenario, TomlSyntaxErrorIsReportedWithLineAndColumn) {
  const auto r = load_scenario(write("format = \"dp-plant scenario 1\"\n[files]\nvessel = \n"));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message().find("TOML parse error at line 3, column"), std::string::npos)
      << r.error().message();
}

TEST_F(BadScenario, BadReferencedVesselFileIsNamed) {
  const std::string p = write(
      "format = \"dp-plant scenario 1\"\n[files]\nvessel = \"/nonexistent/v.json\"\n"
      "thrusters = \"t.json\"\nsensors = \"s.json\"\n[simulation]\nduration_s = 1\nseed = 1\n");
  const auto r = load_scenario(p);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message().find("/nonexistent/v.json"), std::string::npos)
      << r.error().message();
}

}  // namespace
}  // namespace dp::plant
