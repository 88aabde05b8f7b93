// Weight matrix of the Taylor-approximated cost, paper eq. (33), in closed form.
//
// With xi(zeta) = [1, zeta, zeta^2/2!, ..., zeta^N/N!]^T (eq. 29),
//   M^(1) = lambda1 xi(T) xi(T)^T + lambda2 int_0^T xi xi^T dzeta, so entry (i, j), i, j = 0..N:
//   M_ij = lambda1 T^(i+j) / (i! j!) + lambda2 T^(i+j+1) / ((i+j+1) i! j!).
// (The integrand of eq. (20) uses e(t+zeta); the paper prints e(t+T), a typo.)
// The same block serves every output (eq. 33: M = diag(M^(1), M^(2), M^(3)), all equal).
#pragma once

#include <Eigen/Core>

namespace dp::control {

template <int N>
using TaylorWeights = Eigen::Matrix<double, N + 1, N + 1>;

/// M^(1) of eq. (33). The caller validates T > 0 and the lambdas. O(N^2).
template <int N>
[[nodiscard]] TaylorWeights<N> taylor_weights(double horizon_s, double lambda1,
                                              double lambda2) noexcept;

/// xi(zeta) of eq. (29). O(N).
template <int N>
[[nodiscard]] Eigen::Matrix<double, N + 1, 1> taylor_basis(double zeta_s) noexcept;

extern template TaylorWeights<2> taylor_weights<2>(double, double, double) noexcept;
extern template TaylorWeights<3> taylor_weights<3>(double, double, double) noexcept;
extern template TaylorWeights<4> taylor_weights<4>(double, double, double) noexcept;
extern template Eigen::Matrix<double, 3, 1> taylor_basis<2>(double) noexcept;
extern template Eigen::Matrix<double, 4, 1> taylor_basis<3>(double) noexcept;
extern template Eigen::Matrix<double, 5, 1> taylor_basis<4>(double) noexcept;

}  // namespace dp::control
