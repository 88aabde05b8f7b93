// The law (eqs. 32-49): closed-form weights, minimiser of the approximated cost, validation,
// non-finite input, heading wrap, feed-forward and saturation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "firmware/control/nmpc_controller.hpp"
#include "tests/unit/control/table2_vessel.hpp"

namespace dp::control {
namespace {

using test::deg;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Frames, WrapToPiIsHalfOpen) {
  EXPECT_DOUBLE_EQ(wrap_to_pi(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_to_pi(-kPi), kPi);
  EXPECT_NEAR(wrap_to_pi(3.0 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_to_pi(deg(359.0)), deg(-1.0), 1e-12);
  EXPECT_NEAR(wrap_to_pi(deg(-181.0)), deg(179.0), 1e-12);
  EXPECT_DOUBLE_EQ(wrap_to_pi(0.25), 0.25);
}

template <int N>
void check_weights_against_quadrature(double t, double l1, double l2) {
  const TaylorWeights<N> w = taylor_weights<N>(t, l1, l2);
  // Composite Simpson of lambda2 int_0^T xi xi^T (exact for polynomials of degree <= 3 per
  // panel; fine panels make it accurate for degree 2N).
  const int panels = 2000;
  TaylorWeights<N> integral = TaylorWeights<N>::Zero();
  const double h = t / panels;
  for (int k = 0; k <= panels; ++k) {
    const double c = (k == 0 || k == panels) ? 1.0 : (k % 2 == 1 ? 4.0 : 2.0);
    const auto xi = taylor_basis<N>(k * h);
    integral += c * h / 3.0 * (xi * xi.transpose());
  }
  const auto xi_t = taylor_basis<N>(t);
  const TaylorWeights<N> expected = l1 * xi_t * xi_t.transpose() + l2 * integral;
  for (int i = 0; i <= N; ++i) {
    for (int j = 0; j <= N; ++j) {
      EXPECT_NEAR(w(i, j), expected(i, j), 1e-9 * std::abs(expected(i, j)) + 1e-12);
    }
  }
  EXPECT_TRUE((w - w.transpose()).isZero());
}

TEST(TaylorWeights, ClosedFormMatchesEq33Quadrature) {
  check_weights_against_quadrature<2>(9.0, 1.0, 0.0005);
  check_weights_against_quadrature<3>(9.0, 1.0, 0.0005);
  check_weights_against_quadrature<3>(7.5, 0.3, 2.0);
  check_weights_against_quadrature<4>(11.0, 1.0, 0.0005);
}

ControllerInput random_input(std::mt19937& rng) {
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  ControllerInput in;
  in.eta = Vector3{50.0 * uni(rng), 50.0 * uni(rng), kPi * uni(rng)};
  in.nu = Vector3{2.0 * uni(rng), 1.0 * uni(rng), 0.02 * uni(rng)};
  in.eta_d = Vector3{50.0 * uni(rng), 50.0 * uni(rng), kPi * uni(rng)};
  return in;
}

// Compass search with shrinking steps: a derivative-free numerical minimiser of J(u).
template <int N>
double compass_search(const NmpcController<N>& c, const ControllerInput& in, Vector3 u,
                      Vector3 step) {
  double best = c.approximated_cost(in, u);
  for (int iter = 0; iter < 4000 && step.maxCoeff() > 1e-6; ++iter) {
    bool improved = false;
    for (int i = 0; i < 3 && !improved; ++i) {
      for (const double sgn : {1.0, -1.0}) {
        Vector3 trial = u;
        trial(i) += sgn * step(i);
        const double j = c.approximated_cost(in, trial);
        if (j < best) {
          best = j;
          u = trial;
          improved = true;
          break;
        }
      }
    }
    if (!improved) {
      step *= 0.5;
    }
  }
  return best;
}

template <int N>
void check_minimiser(double horizon_s, double lambda3, const Vector3& weights, unsigned seed) {
  NmpcController<N> c;
  NmpcParams p = test::paper_params(horizon_s);
  p.lambda3 = lambda3;
  p.output_weight = weights;
  ASSERT_EQ(c.configure(test::table2_model(), p, test::table3_limits()), Status::kOk);
  std::mt19937 rng(seed);
  for (int trial = 0; trial < 10; ++trial) {
    const ControllerInput in = random_input(rng);
    Vector3 u_star;
    ASSERT_EQ(c.paper_law(in, u_star), Status::kOk);
    const double j_star = c.approximated_cost(in, u_star);
    const double tol = 1e-9 * std::abs(j_star) + 1e-9;
    // Searches from zero and from a perturbed start find nothing lower.
    const Vector3 scale{1e6, 3e5, 7.62e6};
    EXPECT_GE(compass_search(c, in, Vector3::Zero(), scale), j_star - tol);
    EXPECT_GE(compass_search(c, in, u_star + 0.3 * scale, scale), j_star - tol);
    // Random probes at several scales.
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    for (int k = 0; k < 50; ++k) {
      const double s = std::pow(10.0, -(k % 5));
      const Vector3 d{s * scale.x() * uni(rng), s * scale.y() * uni(rng), s * scale.z() * uni(rng)};
      EXPECT_GE(c.approximated_cost(in, u_star + d), j_star - tol);
    }
    // The quadratic form used by step() is the same cost.
    NmpcCostTerms terms;
    ASSERT_EQ(c.cost_terms(in, terms), Status::kOk);
    const Vector3 probe{1e5, -2e4, 3e5};
    EXPECT_NEAR(0.5 * probe.dot(terms.hessian * probe) + terms.gradient.dot(probe) + terms.constant,
                c.approximated_cost(in, probe), 1e-9 * std::abs(c.approximated_cost(in, probe)));
  }
}

TEST(NmpcLaw, IsTheMinimiserOfTheApproximatedCost) {
  check_minimiser<3>(9.0, 0.0, Vector3::Ones(), 11U);
  check_minimiser<2>(7.5, 0.0, Vector3::Ones(), 12U);
  check_minimiser<4>(11.0, 0.0, Vector3::Ones(), 13U);
  check_minimiser<3>(9.0, 1e-12, Vector3{1.0, 2.0, 1e5}, 14U);
}

TEST(NmpcLaw, StepOutputsEq49FeedForwardWhenUnsaturated) {
  NmpcController<3> c;
  ASSERT_EQ(c.configure(test::table2_model(), test::paper_params(9.0), test::table3_limits()),
            Status::kOk);
  ControllerInput in;
  in.eta = Vector3{0.5, -0.3, deg(0.2)};
  in.mu_hat = Vector3{1e4, -2e3, 5e4};
  in.tau_env_hat = Vector3{-3e4, 1e4, -1e5};
  Vector3 u;
  ASSERT_EQ(c.paper_law(in, u), Status::kOk);
  ControllerOutput out;
  ASSERT_EQ(c.step(in, 0.1, out), Status::kOk);
  EXPECT_FALSE(out.saturated);
  EXPECT_TRUE(out.u_law.isApprox(u));
  EXPECT_TRUE(out.tau.isApprox(u + in.mu_hat - in.tau_env_hat));
  EXPECT_EQ(c.counters().saturated_steps.value(), 0U);
}

TEST(NmpcLaw, SaturatesToTable3WithFlagAndCounter) {
  NmpcController<3> c;
  ASSERT_EQ(c.configure(test::table2_model(), test::paper_params(9.0), test::table3_limits()),
            Status::kOk);
  ControllerInput in;
  in.eta_d = Vector3{100.0, 100.0, deg(30.0)};
  ControllerOutput out;
  ASSERT_EQ(c.step(in, 0.1, out), Status::kOk);
  EXPECT_TRUE(out.saturated);
  EXPECT_EQ(c.counters().saturated_steps.value(), 1U);
  const Vector3 lim = test::table3_limits().max_abs;
  EXPECT_TRUE((out.tau.cwiseAbs().array() <= lim.array()).all());
  EXPECT_GT(out.u_law.cwiseAbs().cwiseQuotient(lim).maxCoeff(), 1.0);  // u_law is pre-clip
}

TEST(NmpcLaw, HeadingErrorIsWrapped) {
  NmpcController<3> c;
  ASSERT_EQ(c.configure(test::table2_model(), test::paper_params(9.0), test::table3_limits()),
            Status::kOk);
  ControllerInput a;
  a.eta = Vector3{0.0, 0.0, deg(179.0)};
  a.eta_d = Vector3{0.0, 0.0, deg(-179.0)};
  ControllerInput b = a;
  b.eta.z() = deg(179.0) - 4.0 * kPi;
  b.eta_d.z() = deg(181.0);
  Vector3 ua;
  Vector3 ub;
  ASSERT_EQ(c.paper_law(a, ua), Status::kOk);
  ASSERT_EQ(c.paper_law(b, ub), Status::kOk);
  EXPECT_TRUE(ua.isApprox(ub, 1e-9));
  EXPECT_GT(ua.z(), 0.0);  // error -2 deg: turn clockwise (positive N), the short way round
}

TEST(NmpcLaw, RefusesInvalidParametersAndStaysDisabled) {
  const ControlModel model = test::table2_model();
  const ThrustLimits lim = test::table3_limits();
  NmpcController<3> c;
  std::uint32_t expected_rejects = 0;
  auto refuse = [&](const NmpcParams& p, const ThrustLimits& l) {
    EXPECT_EQ(c.configure(model, p, l), Status::kInvalidArgument);
    ++expected_rejects;
    EXPECT_EQ(c.counters().rejected_params.value(), expected_rejects);
    EXPECT_FALSE(c.enabled());
  };
  NmpcParams p = test::paper_params(9.0);
  for (const double t : {0.0, -1.0, kNaN, kInf}) {
    NmpcParams q = p;
    q.horizon_s = t;
    refuse(q, lim);
  }
  for (const double l2 : {0.0, -1e-4, kNaN}) {
    NmpcParams q = p;
    q.lambda2 = l2;
    refuse(q, lim);
  }
  for (const double l : {-0.1, kNaN, kInf}) {
    NmpcParams q = p;
    q.lambda1 = l;
    refuse(q, lim);
    q = p;
    q.lambda3 = l;
    refuse(q, lim);
  }
  {
    NmpcParams q = p;
    q.output_weight.z() = 0.0;
    refuse(q, lim);
  }
  {
    ThrustLimits bad = lim;
    bad.max_abs.y() = 0.0;
    refuse(p, bad);
    bad.max_abs.y() = kNaN;
    refuse(p, bad);
  }
  // Disabled: zero demand and a status, counted.
  ControllerInput in;
  in.eta_d = Vector3{10.0, 0.0, 0.0};
  ControllerOutput out;
  out.tau = Vector3::Ones();
  EXPECT_EQ(c.step(in, 0.1, out), Status::kNotInitialised);
  EXPECT_TRUE(out.tau.isZero());
  EXPECT_EQ(c.counters().not_initialised.value(), 1U);
  // A valid set enables it; a later invalid set changes nothing.
  ASSERT_EQ(c.configure(model, p, lim), Status::kOk);
  const auto weights_before = c.weights();
  NmpcParams bad = p;
  bad.horizon_s = -9.0;
  EXPECT_EQ(c.configure(model, bad, lim), Status::kInvalidArgument);
  EXPECT_TRUE(c.enabled());
  EXPECT_EQ(c.params().horizon_s, 9.0);
  EXPECT_TRUE(c.weights() == weights_before);
}

TEST(ControlModel, RefusesMassMatrixThatIsNotPositiveDefinite) {
  ControlModel m;
  Matrix3 mass = test::table2_mass();
  mass(2, 2) = -1.0;
  EXPECT_EQ(m.init(mass, test::table2_damping()), Status::kInvalidArgument);
  mass = test::table2_mass();
  mass(1, 2) = mass(2, 1) = 1e9;  // symmetric, indefinite (m22 m33 < m23^2)
  EXPECT_EQ(m.init(mass, test::table2_damping()), Status::kInvalidArgument);
  mass = test::table2_mass();
  mass(0, 0) = kNaN;
  EXPECT_EQ(m.init(mass, test::table2_damping()), Status::kInvalidArgument);
  Matrix3 damping = test::table2_damping();
  damping(1, 1) = kInf;
  EXPECT_EQ(m.init(test::table2_mass(), damping), Status::kInvalidArgument);
  EXPECT_FALSE(m.valid());
  NmpcController<3> c;
  EXPECT_EQ(c.configure(m, test::paper_params(9.0), test::table3_limits()),
            Status::kInvalidArgument);
  EXPECT_FALSE(c.enabled());
}

TEST(NmpcLaw, NonFiniteInputGivesZeroDemandStatusAndCounter) {
  for (const NmpcMode mode : {NmpcMode::kPaper, NmpcMode::kConstrained}) {
    NmpcController<3> c;
    ASSERT_EQ(
        c.configure(test::table2_model(), test::paper_params(9.0, mode), test::table3_limits()),
        Status::kOk);
    ControllerInput good;
    good.eta_d = Vector3{100.0, 100.0, deg(30.0)};
    std::uint32_t count = 0;
    for (int field = 0; field < 5; ++field) {
      for (const double bad : {kNaN, kInf, -kInf}) {
        ControllerInput in = good;
        Vector3* target[] = {&in.eta, &in.nu, &in.eta_d, &in.mu_hat, &in.tau_env_hat};
        (*target[field])(field % 3) = bad;
        ControllerOutput out;
        out.tau = Vector3::Constant(kNaN);
        EXPECT_EQ(c.step(in, 0.1, out), Status::kNotFinite);
        EXPECT_TRUE(out.tau.isZero());
        EXPECT_TRUE(out.u_law.allFinite());
        EXPECT_FALSE(out.saturated);
        EXPECT_EQ(c.counters().non_finite_input.value(), ++count);
      }
    }
    ControllerOutput out;
    EXPECT_EQ(c.step(good, 0.1, out), Status::kOk);  // recovers at once
    EXPECT_TRUE(out.tau.allFinite());
  }
}

TEST(NmpcLaw, HugeButFiniteStateNeverOutputsNaN) {
  NmpcController<4> c;
  ASSERT_EQ(c.configure(test::table2_model(), test::paper_params(9.0), test::table3_limits()),
            Status::kOk);
  ControllerInput in;
  in.eta = Vector3{1e300, -1e300, 1e300};
  in.nu = Vector3{1e200, 1e200, 1e200};
  ControllerOutput out;
  const Status s = c.step(in, 0.1, out);
  EXPECT_TRUE(out.tau.allFinite());
  if (s != Status::kOk) {
    EXPECT_EQ(s, Status::kNotFinite);
    EXPECT_TRUE(out.tau.isZero());
    EXPECT_EQ(c.counters().numerical_failure.value(), 1U);
  }
}

}  // namespace
}  // namespace dp::control
