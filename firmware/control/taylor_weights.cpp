#include "firmware/control/taylor_weights.hpp"

#include <cmath>

namespace dp::control {

template <int N>
Eigen::Matrix<double, N + 1, 1> taylor_basis(double zeta_s) noexcept {
  Eigen::Matrix<double, N + 1, 1> xi;
  xi(0) = 1.0;
  for (int i = 1; i <= N; ++i) {
    xi(i) = xi(i - 1) * zeta_s / static_cast<double>(i);  // zeta^i / i!
  }
  return xi;
}

template <int N>
TaylorWeights<N> taylor_weights(double horizon_s, double lambda1, double lambda2) noexcept {
  const Eigen::Matrix<double, N + 1, 1> xi = taylor_basis<N>(horizon_s);  // T^i / i!
  TaylorWeights<N> weights;
  for (int i = 0; i <= N; ++i) {
    for (int j = 0; j <= N; ++j) {
      const double product = xi(i) * xi(j);  // T^(i+j) / (i! j!)
      // int_0^T zeta^(i+j) dzeta / (i! j!) = T^(i+j+1) / ((i+j+1) i! j!)
      weights(i, j) =
          lambda1 * product + lambda2 * product * horizon_s / static_cast<double>(i + j + 1);
    }
  }
  return weights;
}

template TaylorWeights<2> taylor_weights<2>(double, double, double) noexcept;
template TaylorWeights<3> taylor_weights<3>(double, double, double) noexcept;
template TaylorWeights<4> taylor_weights<4>(double, double, double) noexcept;
template Eigen::Matrix<double, 3, 1> taylor_basis<2>(double) noexcept;
template Eigen::Matrix<double, 4, 1> taylor_basis<3>(double) noexcept;
template Eigen::Matrix<double, 5, 1> taylor_basis<4>(double) noexcept;

}  // namespace dp::control
