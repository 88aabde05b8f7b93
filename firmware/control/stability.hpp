// Stability tooling of paper Sec. 4, for choosing T and the lambdas (Sec. 4.3).
//
// Theorems 1-2 (eqs. 50-67): near a non-singular point each output's error behaves like a
// linear system whose matrix is built from the weight block M^(1) (eq. 33).
// Index convention: the paper's r is such that L_g L_f^(r-2) h != 0, so for this model (input
// in y^(2)) r = 3. With the paper's 1-based M_{i,j} = M^(1)(i-1, j-1) here:
//   A1 (eq. 54) = [[0, 1], [-M(2,0)/M(2,2), -M(2,1)/M(2,2)]]                        (2x2)
//   A2 (eq. 66) = companion of -M(3,0..2)/M(3,3)                                    (3x3, N >= 3)
// Conditions: (55) max Re lambda(A1) < 0; (67) max Re lambda(A2) < 0;
//   (53) lambda3 T / sigma1^2 << M_rr and T^(r-2) / sigma1^2 << M_rr,
//   (65) lambda3 T / sigma2^2 << M_(r+1)(r+1) and T^(r-1) / sigma2^2 << M_(r+1)(r+1),
// reported as ratios (left side / right side); "<<" is taken as ratio < 0.1.
// sigma1 = |L_g1 L_f h1| and sigma2 = |L_g1 L_f^2 h1| are supplied by the caller (e.g. 1/m11 and
// d11/m11^2 for surge at rest, heading 0). Note the ratios are not dimensionless as printed.
//
// Beyond the theorems: linearise the full closed loop (control model + unsaturated law) at the
// target numerically (central differences of the 6-state vector field; tooling only, not used by
// the law) and report its eigenvalues.
#pragma once

#include <Eigen/Core>
#include <complex>

#include "firmware/control/nmpc_controller.hpp"
#include "hal/base/status.hpp"

namespace dp::control {

struct TheoremAnalysis {
  Eigen::Matrix2d a1{Eigen::Matrix2d::Zero()};
  Eigen::Vector2cd a1_eigenvalues{Eigen::Vector2cd::Zero()};
  double a1_max_real{0.0};
  bool condition55{false};
  double condition53_lambda3_ratio{0.0};
  double condition53_horizon_ratio{0.0};
  bool condition53{false};
  bool has_a2{false};  ///< needs N >= 3
  Matrix3 a2{Matrix3::Zero()};
  Eigen::Vector3cd a2_eigenvalues{Eigen::Vector3cd::Zero()};
  double a2_max_real{0.0};
  bool condition67{false};
  double condition65_lambda3_ratio{0.0};
  double condition65_horizon_ratio{0.0};
  bool condition65{false};
};

/// A1, A2, their eigenvalues and conditions (53), (55), (65), (67) from M^(1). sigma1, sigma2,
/// T > 0 and lambda3 >= 0, else kInvalidArgument. O(N) plus two tiny eigenproblems.
template <int N>
[[nodiscard]] Status analyse_theorems(const TaylorWeights<N>& weights, double horizon_s,
                                      double lambda3, double sigma1, double sigma2,
                                      TheoremAnalysis& out) noexcept;

struct ClosedLoopLinearisation {
  Eigen::Matrix<double, 6, 6> jacobian{Eigen::Matrix<double, 6, 6>::Zero()};  ///< x = [eta; nu]
  Eigen::Matrix<std::complex<double>, 6, 1> eigenvalues{
      Eigen::Matrix<std::complex<double>, 6, 1>::Zero()};
  double max_real{0.0};  ///< stability margin: < 0 means locally exponentially stable
};

/// Jacobian at (eta_d, nu = 0) of x_dot = [R nu; A nu + B u(x)], u the law of eq. (48).
/// kNotInitialised if the controller is not configured. 13 law evaluations + a 6x6 eigenproblem.
template <int N>
[[nodiscard]] Status linearise_closed_loop(const NmpcController<N>& controller,
                                           const Vector3& eta_d,
                                           ClosedLoopLinearisation& out) noexcept;

extern template Status analyse_theorems<2>(const TaylorWeights<2>&, double, double, double, double,
                                           TheoremAnalysis&) noexcept;
extern template Status analyse_theorems<3>(const TaylorWeights<3>&, double, double, double, double,
                                           TheoremAnalysis&) noexcept;
extern template Status analyse_theorems<4>(const TaylorWeights<4>&, double, double, double, double,
                                           TheoremAnalysis&) noexcept;
extern template Status linearise_closed_loop<2>(const NmpcController<2>&, const Vector3&,
                                                ClosedLoopLinearisation&) noexcept;
extern template Status linearise_closed_loop<3>(const NmpcController<3>&, const Vector3&,
                                                ClosedLoopLinearisation&) noexcept;
extern template Status linearise_closed_loop<4>(const NmpcController<4>&, const Vector3&,
                                                ClosedLoopLinearisation&) noexcept;

}  // namespace dp::control
