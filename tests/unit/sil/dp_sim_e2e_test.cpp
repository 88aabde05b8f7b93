// dp-sim end to end on a short run (60 s simulated) of the paper's T = 9 s condition-1 scenario:
// the program exits 0, writes timeseries.csv with a header, and summary.json has every metric
// field, finite (optional ones finite or null). Both backends.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include "tests/support/read_text.hpp"

namespace {

using dp::test::read_text;

namespace fs = std::filesystem;
using nlohmann::json;

void expect_finite(const json& j, const std::string& path, bool nullable = false) {
  const json::json_pointer p(path);
  ASSERT_TRUE(j.contains(p)) << path;
  const json& v = j.at(p);
  if (nullable && v.is_null()) return;
  ASSERT_TRUE(v.is_number()) << path << " = " << v.dump();
  EXPECT_TRUE(std::isfinite(v.get<double>())) << path;
}

void run_and_check(const std::string& backend) {
  const fs::path out =
      fs::temp_directory_path() / ("dp_sim_e2e_" + backend + "_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string cmd = std::string("\"") + DP_SIM_EXE + "\" \"" + DP_SIL_SCENARIO_DIR +
                          "/paper/paper_T9_condition1.toml\" --out \"" + out.string() +
                          "\" --duration 60 --quiet --backend " + backend;
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const std::string csv = read_text((out / "timeseries.csv").string());
  const std::string header = csv.substr(0, csv.find('\n'));
  ASSERT_FALSE(header.empty());
  for (const char* col : {"time_s", "north_m", "est_north_m", "sp_heading_deg", "tau_cmd_surge_N",
                          "tau_alloc_yaw_Nm", "saturated", "compute_us"}) {
    EXPECT_NE(header.find(col), std::string::npos) << col;
  }
  const auto lines = static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n'));
  EXPECT_EQ(lines, 602U);  // header + 0..60 s at 0.1 s
  const json s = json::parse(read_text((out / "summary.json").string()));
  EXPECT_EQ(s.at("backend").get<std::string>(), backend);
  for (const char* axis : {"north", "east", "heading"}) {
    const std::string a = std::string("/axes/") + axis;
    for (const char* f :
         {"/step", "/overshoot", "/overshoot_percent", "/final_error", "/iae", "/settle_band"}) {
      expect_finite(s, a + f);
    }
    for (const char* f : {"/rise_time_s", "/settling_time_s", "/t10_s", "/t90_s"}) {
      expect_finite(s, a + f, true);
    }
  }
  for (const char* ax : {"surge", "sway", "yaw"}) {
    const std::string a = std::string("/thrust/") + ax;
    for (const char* f : {"/peak_cmd", "/peak_ratio", "/saturated_fraction", "/total_variation",
                          "/max_step_change", "/limit"}) {
      expect_finite(s, a + f);
    }
  }
  expect_finite(s, "/thrust/saturated_fraction_any");
  expect_finite(s, "/thrust/energy_normalised_s");
  expect_finite(s, "/cost/value_m2s");
  expect_finite(s, "/compute_time_us/median");
  expect_finite(s, "/compute_time_us/p99");
  EXPECT_GT(s.at("/compute_time_us/median"_json_pointer).get<double>(), 0.0);
  ASSERT_TRUE(s.at("thrust").at("thrusters").is_array());
  EXPECT_FALSE(s.at("thrust").at("thrusters").empty());
  // The vessel moved towards the target in 60 s.
  EXPECT_LT(std::abs(s.at("/axes/north/final_error"_json_pointer).get<double>()), 99.0);
  fs::remove_all(out);
}

TEST(DpSimEndToEnd, CoreBackend) {
  run_and_check("core");
}

TEST(DpSimEndToEnd, DpNodeBackend) {
  run_and_check("dpnode");
}

TEST(DpSimEndToEnd, BadScenarioIsRefusedWithExitCode2) {
  const fs::path dir = fs::temp_directory_path() / ("dp_sim_bad_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "bad.toml") << "format = \"dp-sim scenario 1\"\nname = \"x\"\n";
  const std::string cmd = std::string("\"") + DP_SIM_EXE + "\" \"" + (dir / "bad.toml").string() +
                          "\" --out \"" + (dir / "out").string() + "\" 2>\"" +
                          (dir / "err.txt").string() + "\"";
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  const std::string text = read_text((dir / "err.txt").string());
  EXPECT_NE(text.find("field 'plant': missing table"), std::string::npos) << text;
  fs::remove_all(dir);
}

}  // namespace
