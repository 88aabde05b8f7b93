// Output derivatives y^(j), j = 0..N, of the control model (eqs. 16-19) along its flow with the
// input u held constant over the horizon (eq. 24): the Lie-derivative terms of eqs. (35)-(40),
// derived by hand in closed form (no run-time numerical differentiation).
//
// Derivation (see README.md). The outputs are y = eta, so y^(1) = R nu and, by Leibniz,
//   y^(k) = sum_j C(k-1, j) R^(j) nu^(k-1-j),   k >= 1.
// With dR/dt = R S r (S = [[0,-1,0],[1,0,0],[0,0,0]], S^3 = -S) and nu_dot = a = A nu + B u,
// a constant u gives nu^(i) = A^(i-1) a, and
//   R'   = R S r,   R'' = R (S^2 r^2 + S r'),   R''' = R (S^3 r^3 + 3 S^2 r r' + S r''),
//   r' = e3^T a,    r'' = e3^T A a.
// Writing a = a0 + B u (a0 = A nu), r' = r0' + b3 u (b3 = e3^T B), r'' = r0'' + e3^T A B u:
//   y^(2) = R [ r S nu + a0 ]                                          + R B u
//   y^(3) = R [ r^2 S^2 nu + 2 r S a0 + r0' S nu + A a0 ]
//         + R [ 2 r S B + (S nu) b3 + A B ] u                          (no u^2 term: exact in u)
//   y^(4) = R [ -r^3 S nu + 3 r^2 S^2 a0 + 3 r r0' S^2 nu + 3 r0' S a0 + 3 r S A a0 + r0'' S nu
//               + A^2 a0 ]
//         + R [ 3 r^2 S^2 B + 3 r (S^2 nu) b3 + 3 r0' S B + 3 (S a0) b3 + 3 r S A B
//               + (S nu)(e3^T A B) + A^2 B ] u
//         + 3 (b3 u) R S B u                                           (the u^2 term of eq. 39)
// For diagonal M these reproduce the paper's eq. (40), e.g. the (x, u3) entry of y^(3):
// (1/m33)(-u sin psi - v cos psi + d23/m22 sin psi).
// In eq. (39) notation: free.col(j) = q_{.,j,0}, linear[j] = q_{.,j,1}; quad_* = q_{.,4,2}.
#pragma once

#include <array>
#include <cstddef>

#include "firmware/control/control_model.hpp"

namespace dp::control {

template <int N>
struct OutputJet {
  static_assert(N >= 2 && N <= 4, "Taylor order N must be 2, 3 or 4");
  /// Column j: the part of y^(j) independent of u, NED [x_m, y_m, psi_rad] / s^j. Column 0 is eta.
  Eigen::Matrix<double, 3, N + 1> free{Eigen::Matrix<double, 3, N + 1>::Zero()};
  /// linear[j] = d y^(j) / d u (3x3); zero for j < 2 (relative degree 2, eq. 39).
  std::array<Matrix3, static_cast<std::size_t>(N + 1)> linear{};
  /// y^(4) u^2 term: 3 (quad_b3 . u) quad_rsb u. Zero for N < 4.
  Matrix3 quad_rsb{Matrix3::Zero()};
  Eigen::RowVector3d quad_b3{Eigen::RowVector3d::Zero()};
};

/// Fills the jet at state (eta, nu) for model m. Fixed cost: O(N) 3x3 products.
template <int N>
void compute_output_jet(const ControlModel& model, const Vector3& eta, const Vector3& nu,
                        OutputJet<N>& jet) noexcept;

/// Taylor prediction of eq. (27), y(t+zeta) = sum_j zeta^j/j! y^(j)(u), including the u^2 term
/// (N = 4). O(N).
template <int N>
[[nodiscard]] Vector3 predict_output(const OutputJet<N>& jet, const Vector3& u,
                                     double zeta_s) noexcept;

extern template void compute_output_jet<2>(const ControlModel&, const Vector3&, const Vector3&,
                                           OutputJet<2>&) noexcept;
extern template void compute_output_jet<3>(const ControlModel&, const Vector3&, const Vector3&,
                                           OutputJet<3>&) noexcept;
extern template void compute_output_jet<4>(const ControlModel&, const Vector3&, const Vector3&,
                                           OutputJet<4>&) noexcept;
extern template Vector3 predict_output<2>(const OutputJet<2>&, const Vector3&, double) noexcept;
extern template Vector3 predict_output<3>(const OutputJet<3>&, const Vector3&, double) noexcept;
extern template Vector3 predict_output<4>(const OutputJet<4>&, const Vector3&, double) noexcept;

}  // namespace dp::control
