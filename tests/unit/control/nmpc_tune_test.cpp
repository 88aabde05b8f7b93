// Runs the nmpc-tune host command (sim_host/tools) as a subprocess and checks what an engineer
// reads off its CSV: one row per grid point, a stable closed loop, the paper's T trend, peak
// thrust within the limits, and a clear refusal of bad options.
#include <gtest/gtest.h>

#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/run_program.hpp"

namespace {

struct RunResult {
  std::string out;
  int status{-1};
};

RunResult run_tune(const std::string& args) {
  const std::string cmd = std::string(NMPC_TUNE_PATH) + " " + args + " 2>&1";
  const dp::test::ProgramResult p = dp::test::run_program(cmd);
  return RunResult{p.out, p.status};
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, sep)) {
    v.push_back(item);
  }
  return v;
}

/// CSV text (header + rows) to one name->value map per row.
std::vector<std::map<std::string, double>> parse_csv(const std::string& text) {
  const auto rows = split(text, '\n');
  std::vector<std::map<std::string, double>> out;
  if (rows.empty()) {
    return out;
  }
  const auto header = split(rows[0], ',');
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto cells = split(rows[i], ',');
    if (cells.size() != header.size()) {
      continue;
    }
    std::map<std::string, double> row;
    for (std::size_t k = 0; k < header.size(); ++k) {
      row[header[k]] = std::stod(cells[k]);
    }
    out.push_back(row);
  }
  return out;
}

TEST(NmpcTune, PaperModeScanShowsThePapersTrendOnT) {
  const RunResult r = run_tune("--T 7.5,11");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto rows = parse_csv(r.out);
  ASSERT_EQ(rows.size(), 2U) << r.out;
  for (const auto& row : rows) {
    EXPECT_LT(row.at("closed_loop_max_re"), 0.0);  // stable at the target
    EXPECT_LE(row.at("peak_X_N"), 1.0e6 * (1.0 + 1e-9));
    EXPECT_LE(row.at("peak_Y_N"), 3.0e5 * (1.0 + 1e-9));
    EXPECT_LE(row.at("peak_N_Nm"), 7.62e6 * (1.0 + 1e-9));
    EXPECT_GT(row.at("settle_x_s"), 0.0);  // settled within the scenario
  }
  EXPECT_DOUBLE_EQ(rows[0].at("T_s"), 7.5);
  EXPECT_DOUBLE_EQ(rows[1].at("T_s"), 11.0);
  // Paper Sec. 5: larger T responds more slowly and overshoots less in north.
  EXPECT_GT(rows[1].at("rise_x_s"), rows[0].at("rise_x_s"));
  EXPECT_LT(rows[1].at("overshoot_x_m"), rows[0].at("overshoot_x_m"));
}

TEST(NmpcTune, ScansTheLambdaGridAndTheSecondVessel) {
  const RunResult r =
      run_tune(std::string("--vessel ") + DP_MSS_VESSEL + " --T 9 --lambda1 1,2 --lambda2 5e-4");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto rows = parse_csv(r.out);
  ASSERT_EQ(rows.size(), 2U) << r.out;
  EXPECT_DOUBLE_EQ(rows[0].at("lambda1"), 1.0);
  EXPECT_DOUBLE_EQ(rows[1].at("lambda1"), 2.0);
  for (const auto& row : rows) {
    EXPECT_LT(row.at("closed_loop_max_re"), 0.0);
  }
}

TEST(NmpcTune, ConstrainedModeRuns) {
  const RunResult r = run_tune("--mode constrained --w_psi 1e5 --T 9");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto rows = parse_csv(r.out);
  ASSERT_EQ(rows.size(), 1U) << r.out;
  EXPECT_LT(rows[0].at("closed_loop_max_re"), 0.0);
  EXPECT_LT(rows[0].at("overshoot_psi_deg"), 5.0);
}

TEST(NmpcTune, RefusesBadOptionsWithAMessage) {
  const RunResult bad_mode = run_tune("--mode nonsense");
  EXPECT_NE(bad_mode.status, 0);
  EXPECT_NE(bad_mode.out.find("mode"), std::string::npos) << bad_mode.out;
  const RunResult bad_file = run_tune("--vessel /nonexistent/vessel.json");
  EXPECT_NE(bad_file.status, 0);
  EXPECT_NE(bad_file.out.find("/nonexistent/vessel.json"), std::string::npos) << bad_file.out;
}

}  // namespace
