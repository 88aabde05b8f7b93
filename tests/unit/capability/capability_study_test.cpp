// The capability study file: both shipped studies load; a wrong file is refused with the field
// and the reason.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "sim_host/capability/capability_study.hpp"
#include "sim_host/capability/study_inputs.hpp"

namespace dp::capability {
namespace {

const std::string kDir = DP_CAPABILITY_STUDY_DIR;

TEST(CapabilityStudy, ShippedStudiesLoadWithTheirCases) {
  auto p = load_study_inputs(kDir + "/paper_ship_76m.toml");
  ASSERT_TRUE(p.ok()) << p.error().message();
  EXPECT_EQ(p.value().study.directions_deg.size(), 36U);
  EXPECT_EQ(p.value().cases.size(), 1U + 7U + 2U);  // intact, 7 singles, 2 switchboards
  EXPECT_EQ(p.value().cases[0].name, "intact");
  // The switchboards are the package's (thrusters.json failure_group), as the firmware's
  // consequence analysis has them.
  EXPECT_TRUE(p.value().cases[8].group);
  EXPECT_EQ(p.value().cases[8].name, "port switchboard lost");
  EXPECT_EQ(p.value().cases[8].thruster_ids,
            (std::vector<std::string>{"bow_tunnel_1", "stern_tunnel_1", "main_port"}));
  EXPECT_EQ(p.value().cases[9].name, "starboard switchboard lost");
  auto m = load_study_inputs(kDir + "/mss_supply_82m.toml");
  ASSERT_TRUE(m.ok()) << m.error().message();
  EXPECT_EQ(m.value().cases.size(), 1U + 4U + 2U);
}

// Writes the paper study with one line replaced (or appended) next to it, so its relative
// paths still resolve, and loads it.
plant::LoadResult<StudyInputs> load_edited(const std::string& from, const std::string& to) {
  std::ifstream in(kDir + "/paper_ship_76m.toml");
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  if (from.empty()) {
    text += to;
  } else {
    const auto at = text.find(from);
    if (at == std::string::npos) throw std::runtime_error("no '" + from + "' in the study");
    text.replace(at, from.size(), to);
  }
  const std::string path = kDir + "/.edited_test_study.toml";
  {
    std::ofstream out(path);
    out << text;
  }
  auto r = load_study_inputs(path);
  std::filesystem::remove(path);
  return r;
}

void expect_refused(const std::string& from, const std::string& to, const std::string& field,
                    const std::string& reason_part) {
  auto r = load_edited(from, to);
  ASSERT_FALSE(r.ok()) << "accepted: " << to;
  EXPECT_EQ(r.error().field, field) << r.error().message();
  EXPECT_NE(r.error().reason.find(reason_part), std::string::npos) << r.error().message();
  // Every refusal names the study's line (issue 19), also those checked against the package.
  EXPECT_GT(r.error().line, 0U) << r.error().message();
  EXPECT_NE(r.error().message().find(".toml:" + std::to_string(r.error().line) + ": field '"),
            std::string::npos)
      << r.error().message();
}

TEST(CapabilityStudy, WrongFilesAreRefusedWithFieldAndReason) {
  expect_refused("format = \"dp-capability study 1\"", "format = \"dp-capability study 9\"",
                 "format", "expected");
  expect_refused("directions_step_deg = 10", "directions_step_deg = 7",
                 "environment.directions_step_deg", "divide 360");
  expect_refused("directions_step_deg = 10", "directions_deg = [0, 90, 45]",
                 "environment.directions_deg[2]", "ascending");
  expect_refused("directions_step_deg = 10", "directions_step_deg = 10\ndirections_deg = [0]",
                 "environment.directions_deg", "exactly one");
  expect_refused("gamma = 3.3", "gama = 3.3", "environment.gama", "unknown field");
  expect_refused("spectrum = \"jonswap\"", "spectrum = \"bretschneider\"", "environment.spectrum",
                 "unknown spectrum");
  expect_refused("period = \"peak\"", "period = \"zero_crossing\"", "environment.period", "peak");
  expect_refused("resolution = 0.01", "resolution = 2", "level1.resolution", "must be in");
  // The study's own groups (the package's come from thrusters.json failure_group).
  expect_refused("",
                 "\n[[failures.group]]\nname = \"x\"\nthrusters = [\"main_port\", "
                 "\"main_portside\"]\nsource = \"test\"\n",
                 "failures.group[0].thrusters[1]", "unknown thruster");
  expect_refused("", "\n[[failures.group]]\nname = \"x\"\nthrusters = [\"main_port\"]\n",
                 "failures.group[0].source", "missing field");
  expect_refused("single_thrusters = true", "single_thrusters = true\npackage_groups = 1",
                 "failures.package_groups", "");
  expect_refused("vessel = \"../../../firmware/config/vessels/paper_ship_76m\"",
                 "vessel = \"no_such_package\"", "vessel", "no_such_package");
  expect_refused("hydrodynamics = \"../../data/vessels/paper_ship_76m_6dof.json\"",
                 "hydrodynamics = \"nothing.json\"", "hydrodynamics", "nothing.json");
  expect_refused("failure_time_s = 600.0", "failure_time_s = 1200.0", "level3.failure_time_s",
                 "between settle_s and duration_s");
  expect_refused("seeds = [1]", "seeds = []", "level3.seeds", "non-empty");
  expect_refused("seeds = [1]", "seeds = [1, -2]", "level3.seeds[1]", "");
  expect_refused("footprint_radius_m = 5.0", "footprint_radius_m = -5.0",
                 "level3.footprint_radius_m", "");
  expect_refused("heading_band_deg = 3.0", "heading_band = 3.0", "level3.heading_band",
                 "unknown field");
}

}  // namespace
}  // namespace dp::capability
