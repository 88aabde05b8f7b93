// Fluid-memory force mu_hat for eq. (49) of the paper (tau = u + mu - tau_env), from the
// estimated velocity with the firmware's copy of the horizontal memory model (paper eqs. (5),
// (6), (13), (14); state-space identification of the MSS ShipX supply vessel, Froude-scaled to
// 76.2 m, firmware/config/vessels/paper_ship_76m/estimation.json):
//   x_ij' = Ar_ij x_ij + Br_ij nu_j,   mu_i = sum_j (Cr_ij x_ij + Dr_ij nu_j)
// for the pairs (surge,surge), (sway,sway), (sway,yaw), (yaw,sway), (yaw,yaw). delta nu = nu
// (DP: forward speed U = 0). Exact zero-order-hold discretisation computed at init (matrix
// exponential of the augmented [Ar Br; 0 0] h by scaling and squaring with a 16-term Taylor
// series; Moler and Van Loan 2003, method 3), so step() is exact for piecewise-constant nu.
#pragma once

#include <array>
#include <cstddef>

#include "firmware/estimation/types.hpp"
#include "hal/base/status.hpp"

namespace dp::estimation {

inline constexpr std::size_t kMemoryOrder = 4;
inline constexpr std::size_t kMemoryPairs = 5;

struct MemoryPair {
  std::size_t output_dof{0};  ///< 0 surge, 1 sway, 2 yaw
  std::size_t input_dof{0};
  std::size_t order{0};  ///< 1..kMemoryOrder (the rest is zero padding)
  Eigen::Matrix<double, 4, 4> a{Eigen::Matrix<double, 4, 4>::Zero()};
  Eigen::Matrix<double, 4, 1> b{Eigen::Matrix<double, 4, 1>::Zero()};
  Eigen::Matrix<double, 1, 4> c{Eigen::Matrix<double, 1, 4>::Zero()};
  double d{0.0};
};

struct FluidMemoryConfig {
  std::array<MemoryPair, kMemoryPairs> pairs{};
  std::size_t pair_count{0};
  double period_s{0.1};  ///< step (s); in a DpNodeConfig DpNode::init sets it from period_ns
};

class FluidMemory {
 public:
  /// Validates (finite, dof < 3, order 1..4, zero padding, stable: ||Ad^64|| < 1 for the
  /// discretised model, which implies spectral radius < 1) and discretises.
  /// kInvalidArgument on failure. O(pairs * order^3).
  [[nodiscard]] Status init(const FluidMemoryConfig& cfg) noexcept;
  /// Advances with nu held over the period and returns mu_hat (body, [N N N m]). O(pairs).
  [[nodiscard]] Vector3 step(const Vector3& nu) noexcept;
  /// mu_hat at the present state for velocity nu (no state change). O(pairs).
  [[nodiscard]] Vector3 output(const Vector3& nu) const noexcept;
  void reset() noexcept;

 private:
  std::array<MemoryPair, kMemoryPairs> pairs_{};
  std::array<Eigen::Matrix<double, 4, 4>, kMemoryPairs> ad_{};
  std::array<Eigen::Matrix<double, 4, 1>, kMemoryPairs> bd_{};
  std::array<Eigen::Matrix<double, 4, 1>, kMemoryPairs> x_{};
  std::size_t count_{0};
  bool initialised_{false};
};

}  // namespace dp::estimation
