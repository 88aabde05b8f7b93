// Runs the nmpc-eval host command on CSV rows and compares with the in-process law.
#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/support/run_program.hpp"
#include "tests/unit/control/table2_vessel.hpp"

namespace dp::control {
namespace {

struct RunResult {
  std::string out;
  int status{-1};
};

RunResult run_eval(const std::string& input, const std::string& args) {
  // One file per test process: ctest runs the test cases in parallel.
  const std::string in_path =
      testing::TempDir() + "nmpc_eval_in_" + std::to_string(static_cast<long>(getpid())) + ".csv";
  {
    std::ofstream f(in_path);
    f << input;
  }
  const std::string cmd = std::string(NMPC_EVAL_PATH) + " " + args + " < " + in_path;
  const dp::test::ProgramResult p = dp::test::run_program(cmd);
  std::remove(in_path.c_str());
  return RunResult{p.out, p.status};
}

std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream ss(s);
  std::string l;
  while (std::getline(ss, l)) {
    v.push_back(l);
  }
  return v;
}

Vector3 parse3(const std::string& l) {
  Vector3 v;
  std::stringstream ss(l);
  char c = 0;
  ss >> v.x() >> c >> v.y() >> c >> v.z();
  return v;
}

TEST(NmpcEval, PrintsTheLawPerRowAndNamesBadRows) {
  const std::string input =
      "x,y,psi,u,v,r,x_d,y_d,psi_d\n"
      "0,0,0,0,0,0,100,100,0.5235987756\n"
      "1,2,abc,0,0,0,0,0,0\n"
      "0.5,-0.3,0.0035,0.1,0.02,0.001,0,0,0\n"
      "1,2,3\n"
      "3,4,3.1,0,0,0,0,0,-3.1\n";
  const RunResult r = run_eval(input, "--T 9 --lambda1 1 --lambda2 0.0005 --lambda3 0 --order 3");
  EXPECT_EQ(r.status, 2);  // some rows were bad
  const auto out = lines(r.out);
  ASSERT_EQ(out.size(), 5U);
  EXPECT_EQ(out[1].rfind("error: row 3", 0), 0U) << out[1];
  EXPECT_EQ(out[3].rfind("error: row 5", 0), 0U) << out[3];

  NmpcController<3> c;
  ASSERT_EQ(c.configure(test::table2_model(), test::paper_params(9.0), test::table3_limits()),
            Status::kOk);
  const std::array<std::array<double, 9>, 3> rows{{{0, 0, 0, 0, 0, 0, 100, 100, 0.5235987756},
                                                   {0.5, -0.3, 0.0035, 0.1, 0.02, 0.001, 0, 0, 0},
                                                   {3, 4, 3.1, 0, 0, 0, 0, 0, -3.1}}};
  const std::array<std::size_t, 3> out_idx{0, 2, 4};
  for (std::size_t k = 0; k < rows.size(); ++k) {
    ControllerInput in;
    in.eta = Vector3{rows[k][0], rows[k][1], rows[k][2]};
    in.nu = Vector3{rows[k][3], rows[k][4], rows[k][5]};
    in.eta_d = Vector3{rows[k][6], rows[k][7], rows[k][8]};
    Vector3 u;
    ASSERT_EQ(c.paper_law(in, u), Status::kOk);
    const Vector3 got = parse3(out[out_idx[k]]);
    EXPECT_TRUE(got.isApprox(u, 1e-8)) << out[out_idx[k]] << " vs " << u.transpose();
  }
}

TEST(NmpcEval, ConstrainedModePrintsTheBoxedOptimum) {
  const RunResult r = run_eval("0,0,0,0,0,0,100,100,0.5235987756\n", "--mode constrained");
  EXPECT_EQ(r.status, 0);
  const Vector3 got = parse3(r.out);
  const Vector3 lim = test::table3_limits().max_abs;
  EXPECT_TRUE((got.cwiseAbs().array() <= lim.array() * (1.0 + 1e-12)).all()) << r.out;
}

TEST(NmpcEval, RefusesInvalidParameters) {
  EXPECT_EQ(run_eval("0,0,0,0,0,0,0,0,0\n", "--T -1").status, 1);
  EXPECT_EQ(run_eval("0,0,0,0,0,0,0,0,0\n", "--lambda2 0").status, 1);
  EXPECT_EQ(run_eval("0,0,0,0,0,0,0,0,0\n", "--order 5").status, 1);
}

}  // namespace
}  // namespace dp::control
