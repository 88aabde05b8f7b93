// The analytic Taylor prediction (eqs. 27-31, 39-40) against an accurate integration of the
// model: its error must shrink as zeta^(N+1).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "firmware/control/output_jet.hpp"
#include "sim_host/tools/model3dof_sim.hpp"
#include "tests/unit/control/table2_vessel.hpp"

namespace dp::control {
namespace {

// A general (non-diagonal, non-symmetric) positive-definite M and a coupled D, to exercise the
// full M^-1 path; Table 2 magnitudes.
Matrix3 general_mass() {
  Matrix3 m = test::table2_mass();
  m(1, 2) = 2.0e7;
  m(2, 1) = 1.5e7;
  m(0, 1) = 1.0e5;
  return m;
}
Matrix3 general_damping() {
  Matrix3 d = test::table2_damping();
  d(0, 1) = 1.0e4;
  d(2, 0) = -2.0e5;
  return d;
}

// Accurate flow of the model over zeta with constant u (RK4, tiny steps).
Vector3 true_output(const Matrix3& m, const Matrix3& d, const Vector3& eta, const Vector3& nu,
                    const Vector3& u, double zeta) {
  const sim::Model3DofSim plant(m, d);
  sim::State6 s;
  s << eta, nu;
  const int n = 400;
  for (int i = 0; i < n; ++i) {
    plant.rk4(s, u, zeta / n);
  }
  return s.head<3>();
}

template <int N>
void check_order(const Matrix3& m, const Matrix3& d, unsigned seed) {
  ControlModel model;
  ASSERT_EQ(model.init(m, d), Status::kOk);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 8; ++trial) {
    const Vector3 eta{5.0 * uni(rng), 5.0 * uni(rng), 3.0 * uni(rng)};
    const Vector3 nu{2.0 * uni(rng), 1.0 * uni(rng), 0.05 * uni(rng)};
    const Vector3 u{1e6 * uni(rng), 3e5 * uni(rng), 7.62e6 * uni(rng)};
    OutputJet<N> jet;
    compute_output_jet<N>(model, eta, nu, jet);
    // zeta = 2, 1, 0.5 s: short against the vessel's time constants (9-105 s).
    double prev = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double zeta = 2.0 / std::pow(2.0, k);
      const double err =
          (predict_output<N>(jet, u, zeta) - true_output(m, d, eta, nu, u, zeta)).norm();
      if (k > 0 && prev > 1e-11) {
        // Halving zeta divides the error by 2^(N+1).
        const double slope = std::log2(prev / err);
        EXPECT_NEAR(slope, N + 1, 0.35) << "N=" << N << " trial " << trial << " zeta " << zeta;
        ++checked;
      }
      prev = err;
    }
  }
  EXPECT_GT(checked, 8);
}

TEST(OutputJet, PredictionErrorShrinksAsZetaToTheNPlus1DiagonalM) {
  check_order<2>(test::table2_mass(), test::table2_damping(), 1U);
  check_order<3>(test::table2_mass(), test::table2_damping(), 2U);
  check_order<4>(test::table2_mass(), test::table2_damping(), 3U);
}

TEST(OutputJet, PredictionErrorShrinksAsZetaToTheNPlus1GeneralM) {
  check_order<2>(general_mass(), general_damping(), 4U);
  check_order<3>(general_mass(), general_damping(), 5U);
  check_order<4>(general_mass(), general_damping(), 6U);
}

TEST(OutputJet, ReproducesPaperEq40ForDiagonalM) {
  const ControlModel model = test::table2_model();
  const double m11 = 5.3122e6;
  const double m22 = 8.2831e6;
  const double m33 = 3.7454e9;
  const double d23 = -4.3933e6;
  const Vector3 eta{1.0, 2.0, 0.7};
  const Vector3 nu{0.8, -0.3, 0.01};
  OutputJet<3> jet;
  compute_output_jet<3>(model, eta, nu, jet);
  const double c = std::cos(eta.z());
  const double s = std::sin(eta.z());
  EXPECT_NEAR(jet.linear[2](0, 0), c / m11, 1e-20);   // L_g1 L_f h1
  EXPECT_NEAR(jet.linear[2](0, 1), -s / m22, 1e-20);  // L_g2 L_f h1
  EXPECT_NEAR(jet.linear[2](1, 0), s / m11, 1e-20);   // L_g1 L_f h2
  EXPECT_NEAR(jet.linear[2](1, 1), c / m22, 1e-20);   // L_g2 L_f h2
  // L_g3 L_f^2 h1, L_g3 L_f^2 h2 (eq. 40)
  EXPECT_NEAR(jet.linear[3](0, 2), (-nu.x() * s - nu.y() * c + d23 / m22 * s) / m33, 1e-22);
  EXPECT_NEAR(jet.linear[3](1, 2), (nu.x() * c - nu.y() * s - d23 / m22 * c) / m33, 1e-22);
  // No input reaches y1, y2 before the second derivative (eq. 43).
  EXPECT_TRUE(jet.linear[0].isZero());
  EXPECT_TRUE(jet.linear[1].isZero());
}

}  // namespace
}  // namespace dp::control
