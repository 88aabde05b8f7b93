#include "firmware/allocation/power_qp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/LU>

namespace {

using dp::Vector3;
using dp::allocation::PowerQpProblem;
using dp::allocation::solve_power_qp;

PowerQpProblem random_problem(std::mt19937& rng, std::size_t n) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> wd(0.5, 2.0);
  PowerQpProblem p;
  p.n = n;
  for (std::size_t i = 0; i < n; ++i) {
    p.b.col(static_cast<Eigen::Index>(i)) = Vector3{u(rng), u(rng), u(rng)};
    p.w[i] = wd(rng);
    p.lo[i] = -1.0;
    p.hi[i] = 1.0;
  }
  p.eps = Vector3::Constant(1.0e-9);
  return p;
}

// Without active bounds the solution is the weighted pseudo-inverse f = W^-1 B^T (B W^-1 B^T)^-1 t
// (Fossen 2021 eq. 11.xx, minimum-norm generalised inverse).
TEST(BoxQp, UnconstrainedMatchesWeightedPseudoInverse) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 50; ++trial) {
    PowerQpProblem p = random_problem(rng, 6);
    for (std::size_t i = 0; i < p.n; ++i) {
      p.lo[i] = -1.0e6;
      p.hi[i] = 1.0e6;
    }
    p.t = Vector3{0.3, -0.2, 0.1};
    p.eps = Vector3::Constant(1.0e-13);  // (near) hard equality: compare with the exact inverse
    const auto b = p.b.leftCols<6>();
    Eigen::Matrix<double, 6, 6> winv = Eigen::Matrix<double, 6, 6>::Zero();
    for (std::size_t i = 0; i < 6; ++i) {
      winv(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)) = 1.0 / p.w[i];
    }
    const Eigen::Matrix<double, 6, 1> f_ref =
        winv * b.transpose() * (b * winv * b.transpose()).inverse() * p.t;
    const auto r = solve_power_qp(p, 30);
    ASSERT_TRUE(r.converged);
    EXPECT_LE(r.iterations, 2);
    for (std::size_t i = 0; i < 6; ++i) {
      EXPECT_NEAR(r.f[i], f_ref(static_cast<Eigen::Index>(i)), 1e-9);
    }
  }
}

// Box-constrained: KKT conditions of the primal hold at the returned point: feasibility,
// stationarity w_i f_i - (B^T nu)_i = 0 on free variables, correct multiplier signs at bounds.
TEST(BoxQp, SatisfiesKktWithActiveBounds) {
  std::mt19937 rng(2);
  int with_active = 0;
  for (int trial = 0; trial < 200; ++trial) {
    PowerQpProblem p = random_problem(rng, 8);
    std::uniform_real_distribution<double> u(-2.5, 2.5);
    p.t = Vector3{u(rng), u(rng), u(rng)};
    const auto r = solve_power_qp(p, 30);
    ASSERT_TRUE(r.converged) << trial;
    EXPECT_LE(r.iterations, 15);
    Vector3 bf = Vector3::Zero();
    bool active = false;
    for (std::size_t i = 0; i < p.n; ++i) {
      const auto col = p.b.col(static_cast<Eigen::Index>(i));
      ASSERT_GE(r.f[i], p.lo[i]);
      ASSERT_LE(r.f[i], p.hi[i]);
      const double g = p.w[i] * r.f[i] - col.dot(r.nu);  // gradient of the Lagrangian
      if (r.f[i] > p.lo[i] && r.f[i] < p.hi[i]) {
        EXPECT_NEAR(g, 0.0, 1e-9);
      } else if (r.f[i] == p.hi[i]) {
        EXPECT_LE(g, 1e-9);
        active = true;
      } else {
        EXPECT_GE(g, -1e-9);
        active = true;
      }
      bf += col * r.f[i];
    }
    with_active += active ? 1 : 0;
    // The residual equals eps .* nu (the slack of the primal); round-off grows with |nu|.
    EXPECT_LT((p.t - bf - p.eps.cwiseProduct(r.nu)).norm(), 1e-9 + 1e-15 * r.nu.norm());
  }
  EXPECT_GT(with_active, 50);  // the sample really exercises active bounds
}

TEST(BoxQp, IterateIsAdmissibleEvenWhenStoppedEarly) {
  std::mt19937 rng(3);
  PowerQpProblem p = random_problem(rng, 8);
  p.t = Vector3{5.0, 5.0, 5.0};  // far outside the attainable set
  const auto r = solve_power_qp(p, 1);
  for (std::size_t i = 0; i < p.n; ++i) {
    EXPECT_GE(r.f[i], p.lo[i]);
    EXPECT_LE(r.f[i], p.hi[i]);
  }
}

}  // namespace
