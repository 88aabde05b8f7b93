// The exact box-constrained QP (27-face enumeration) against the KKT conditions and a dense
// search.
#include <gtest/gtest.h>

#include <random>

#include "firmware/control/box_qp3.hpp"

namespace dp::control {
namespace {

Matrix3 random_spd(std::mt19937& rng) {
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  Matrix3 a;
  for (int i = 0; i < 9; ++i) {
    a(i) = uni(rng);
  }
  return a * a.transpose() + 0.05 * Matrix3::Identity();
}

TEST(BoxQp, SatisfiesKktConditionsOnRandomProblems) {
  std::mt19937 rng(7U);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  int bound_cases = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Matrix3 h = random_spd(rng);
    const Vector3 g{3.0 * uni(rng), 3.0 * uni(rng), 3.0 * uni(rng)};
    const Vector3 lo{-0.5 - uni(rng) * 0.4, -1.0, -0.2};
    const Vector3 hi{0.6, 0.3 + 0.2 * uni(rng), 1.0};
    BoxQp3Result r;
    ASSERT_EQ(solve_box_qp3(h, g, lo, hi, r), Status::kOk);
    const Vector3 grad = h * r.u + g;
    for (int i = 0; i < 3; ++i) {
      ASSERT_GE(r.u(i), lo(i));
      ASSERT_LE(r.u(i), hi(i));
      const bool at_lo = r.u(i) <= lo(i) + 1e-12;
      const bool at_hi = r.u(i) >= hi(i) - 1e-12;
      if (at_lo) {
        EXPECT_GE(grad(i), -1e-9);
      } else if (at_hi) {
        EXPECT_LE(grad(i), 1e-9);
      } else {
        EXPECT_NEAR(grad(i), 0.0, 1e-9);
      }
      bound_cases += (at_lo || at_hi) ? 1 : 0;
    }
    EXPECT_NEAR(r.cost, 0.5 * r.u.dot(h * r.u) + g.dot(r.u), 1e-12);
  }
  EXPECT_GT(bound_cases, 1000);  // the test exercised the constrained faces
}

TEST(BoxQp, NoGridPointIsBetter) {
  std::mt19937 rng(8U);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Matrix3 h = random_spd(rng);
    const Vector3 g{3.0 * uni(rng), 3.0 * uni(rng), 3.0 * uni(rng)};
    const Vector3 lo = -Vector3::Ones();
    const Vector3 hi = Vector3::Ones();
    BoxQp3Result r;
    ASSERT_EQ(solve_box_qp3(h, g, lo, hi, r), Status::kOk);
    const int n = 20;
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; j <= n; ++j) {
        for (int k = 0; k <= n; ++k) {
          const Vector3 u =
              lo + (hi - lo).cwiseProduct(Vector3{static_cast<double>(i), static_cast<double>(j),
                                                  static_cast<double>(k)} /
                                          static_cast<double>(n));
          EXPECT_GE(0.5 * u.dot(h * u) + g.dot(u), r.cost - 1e-12);
        }
      }
    }
  }
}

TEST(BoxQp, InteriorOptimumIsTheUnconstrainedOne) {
  const Matrix3 h = Vector3{2.0, 3.0, 4.0}.asDiagonal();
  const Vector3 g{-1.0, 1.5, 0.0};
  BoxQp3Result r;
  ASSERT_EQ(solve_box_qp3(h, g, -Vector3::Ones(), Vector3::Ones(), r), Status::kOk);
  EXPECT_TRUE(r.u.isApprox(Vector3{0.5, -0.5, 0.0}));
  EXPECT_EQ(r.active_mask, 0U);
}

TEST(BoxQp, RejectsBadProblems) {
  BoxQp3Result r;
  r.u = Vector3{9.0, 9.0, 9.0};
  Matrix3 indefinite = Matrix3::Identity();
  indefinite(1, 1) = -1.0;
  EXPECT_EQ(solve_box_qp3(indefinite, Vector3::Zero(), -Vector3::Ones(), Vector3::Ones(), r),
            Status::kInvalidArgument);
  EXPECT_EQ(
      solve_box_qp3(Matrix3::Identity(), Vector3::Zero(), Vector3::Ones(), -Vector3::Ones(), r),
      Status::kInvalidArgument);
  EXPECT_EQ(r.u, Vector3(9.0, 9.0, 9.0));
}

}  // namespace
}  // namespace dp::control
