// dp-tune end to end: a two-point grid over two short scenarios of the station-keeping set
// prints one row per combination (worst case over the set) with the Pareto marks, writes the
// CSV, and refuses bad arguments and bad field values with exit code 2.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include "tests/support/read_text.hpp"

namespace {

namespace fs = std::filesystem;
using dp::test::read_text;

struct Result {
  int exit_code{-1};
  std::string out;
};

Result run(const std::string& args) {
  const std::string cmd = std::string("\"") + DP_TUNE_EXE + "\" " + args + " 2>&1";
  Result r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = ::pclose(p);
  r.exit_code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

const std::string kSet = std::string(DP_SIL_SCENARIO_DIR) + "/station_keeping/";

TEST(DpTune, GridRowsParetoMarksAndCsv) {
  const fs::path csv =
      fs::temp_directory_path() / ("dp_tune_" + std::to_string(::getpid()) + ".csv");
  const Result r = run("--scenario " + kSet + "hold_c2_gnss10hz.toml --scenario " + kSet +
                       "hold_c2_gnss1hz.toml --set simulation.duration_s=180 "
                       "--grid \"controller.axis_horizon_s=[9,9,9]|[15,15,9]\" --jobs 2 --csv " +
                       csv.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("2 combinations x 2 scenarios"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[9,9,9]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[15,15,9]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find('*'), std::string::npos) << "no Pareto mark:\n" << r.out;
  const std::string c = read_text(csv.string());
  EXPECT_EQ(std::count(c.begin(), c.end(), '\n'), 3) << c;  // header + 2 rows
  EXPECT_EQ(c.rfind("controller.axis_horizon_s;tv_surge;tv_sway", 0), 0U) << c;
  fs::remove(csv);
}

TEST(DpTune, TheLongerPositionHorizonMovesThrustLess) {
  // The trade-off the tool is for: 15 s on position against the paper's 9 s (the rest the
  // firmware default) cuts the sway force variation.
  const Result r = run("--scenario " + kSet +
                       "hold_c2_gnss10hz.toml --set simulation.duration_s=240 "
                       "--grid \"controller.axis_horizon_s=[9,9,9]|[15,15,9]\" --per-scenario");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  auto tv_sway = [&](const std::string& label) {
    const std::size_t at = r.out.find("\n" + label + " ");
    EXPECT_NE(at, std::string::npos) << label << "\n" << r.out;
    if (at == std::string::npos) return 0.0;
    double x = 0.0, y = 0.0;
    const std::string line = r.out.substr(at + 1 + label.size());
    EXPECT_EQ(std::sscanf(line.c_str(), " %*c %lf %lf", &x, &y) == 2 ||
                  std::sscanf(line.c_str(), " %lf %lf", &x, &y) == 2,
              true)
        << line;
    return y;
  };
  const double paper = tv_sway("[9,9,9]");
  const double ship = tv_sway("[15,15,9]");
  EXPECT_GT(paper, 1.3 * ship) << r.out;
}

TEST(DpTune, BadArgumentsAndFieldsAreRefused) {
  EXPECT_EQ(run("").exit_code, 2);
  EXPECT_EQ(
      run("--scenario " + kSet + "hold_c2_gnss10hz.toml --grid controller.horizon_s").exit_code, 2);
  EXPECT_EQ(run("--scenario " + kSet + "hold_c2_gnss10hz.toml --jobs 0").exit_code, 2);
  EXPECT_EQ(run("--scenario " + kSet + "hold_c2_gnss10hz.toml --bogus").exit_code, 2);
  const Result bad = run("--scenario " + kSet +
                         "hold_c2_gnss10hz.toml --set simulation.duration_s=60 "
                         "--grid \"controller.horizon_s=-3|12\"");
  EXPECT_EQ(bad.exit_code, 2) << bad.out;
  EXPECT_NE(bad.out.find("controller.horizon_s"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("failed"), std::string::npos) << bad.out;
}

}  // namespace
