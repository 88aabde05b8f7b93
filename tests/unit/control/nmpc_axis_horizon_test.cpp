// Per-output horizons (NmpcParams::axis_horizon_s): one T for all outputs is the paper's law;
// per-output horizons keep the law the minimiser of its approximated cost, and a longer horizon
// on one output lowers that output's feedback gain only.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "firmware/control/nmpc_controller.hpp"
#include "tests/unit/control/table2_vessel.hpp"

namespace dp::control {
namespace {

Vector3 law(const NmpcParams& p, const ControllerInput& in) {
  NmpcController<3> c;
  EXPECT_EQ(c.configure(test::table2_model(), p, test::table3_limits()), Status::kOk);
  Vector3 u = Vector3::Zero();
  EXPECT_EQ(c.paper_law(in, u), Status::kOk);
  return u;
}

TEST(NmpcAxisHorizon, EqualAxisHorizonsAreThePaperLaw) {
  std::mt19937 rng(7U);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  NmpcParams same = test::paper_params(9.0);
  same.axis_horizon_s = Vector3::Constant(9.0);
  for (int k = 0; k < 20; ++k) {
    ControllerInput in;
    in.eta = Vector3{20.0 * uni(rng), 20.0 * uni(rng), 0.5 * uni(rng)};
    in.nu = Vector3{uni(rng), 0.5 * uni(rng), 0.01 * uni(rng)};
    const Vector3 a = law(test::paper_params(9.0), in);
    const Vector3 b = law(same, in);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(a(i), b(i), 1e-9 * std::abs(a(i)) + 1e-9);
    }
  }
}

TEST(NmpcAxisHorizon, LawIsTheMinimiserOfItsCost) {
  NmpcParams p = test::paper_params(9.0);
  p.axis_horizon_s = Vector3{20.0, 15.0, 6.0};
  NmpcController<3> c;
  ASSERT_EQ(c.configure(test::table2_model(), p, test::table3_limits()), Status::kOk);
  EXPECT_FALSE((c.axis_weights(0) - c.axis_weights(2)).isZero());
  std::mt19937 rng(9U);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const Vector3 scale{1e6, 3e5, 7.62e6};
  for (int trial = 0; trial < 10; ++trial) {
    ControllerInput in;
    in.eta = Vector3{30.0 * uni(rng), 30.0 * uni(rng), 1.0 * uni(rng)};
    in.nu = Vector3{uni(rng), 0.5 * uni(rng), 0.01 * uni(rng)};
    Vector3 u;
    ASSERT_EQ(c.paper_law(in, u), Status::kOk);
    const double j = c.approximated_cost(in, u);
    // The quadratic form (H, g, c) is the same cost, constant included.
    NmpcCostTerms terms;
    ASSERT_EQ(c.cost_terms(in, terms), Status::kOk);
    for (int k = 0; k < 5; ++k) {
      const Vector3 v{scale.x() * uni(rng), scale.y() * uni(rng), scale.z() * uni(rng)};
      const double form = 0.5 * v.dot(terms.hessian * v) + terms.gradient.dot(v) + terms.constant;
      EXPECT_NEAR(form, c.approximated_cost(in, v), 1e-9 * std::abs(form) + 1e-6);
    }
    for (int k = 0; k < 200; ++k) {
      const double s = std::pow(10.0, -(k % 5));
      const Vector3 d{s * scale.x() * uni(rng), s * scale.y() * uni(rng), s * scale.z() * uni(rng)};
      EXPECT_GE(c.approximated_cost(in, u + d), j - 1e-9 * std::abs(j) - 1e-9);
    }
  }
}

TEST(NmpcAxisHorizon, LongerHorizonLowersOnlyThatAxisGain) {
  ControllerInput north;  // 1 m north of the setpoint, at rest, heading 0
  north.eta = Vector3{1.0, 0.0, 0.0};
  ControllerInput yaw;  // 1 deg off
  yaw.eta = Vector3{0.0, 0.0, 1.0 * dp::kRadPerDeg};
  NmpcParams slow_x = test::paper_params(9.0);
  slow_x.axis_horizon_s = Vector3{18.0, 0.0, 0.0};  // 0: horizon_s
  const Vector3 ux_paper = law(test::paper_params(9.0), north);
  const Vector3 ux_slow = law(slow_x, north);
  // Position gain ~ 2 m / T^2: twice the horizon, about a quarter of the surge demand.
  EXPECT_LT(std::abs(ux_slow.x()), 0.35 * std::abs(ux_paper.x()));
  EXPECT_GT(std::abs(ux_slow.x()), 0.15 * std::abs(ux_paper.x()));
  const Vector3 uy_paper = law(test::paper_params(9.0), yaw);
  const Vector3 uy_slow = law(slow_x, yaw);
  EXPECT_NEAR(uy_slow.z(), uy_paper.z(), 1e-3 * std::abs(uy_paper.z()));
}

TEST(NmpcAxisHorizon, NegativeOrNonFiniteAxisHorizonIsRefused) {
  NmpcController<3> c;
  NmpcParams p = test::paper_params(9.0);
  p.axis_horizon_s = Vector3{10.0, -1.0, 0.0};
  EXPECT_EQ(c.configure(test::table2_model(), p, test::table3_limits()), Status::kInvalidArgument);
  p.axis_horizon_s = Vector3{10.0, std::nan(""), 0.0};
  EXPECT_EQ(c.configure(test::table2_model(), p, test::table3_limits()), Status::kInvalidArgument);
  EXPECT_FALSE(c.enabled());
}

}  // namespace
}  // namespace dp::control
