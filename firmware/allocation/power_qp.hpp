// Minimum-power allocation with box limits: a separable strictly convex QP, solved by a primal
// active-set method on the bounds (Nocedal and Wright 2006, Alg. 16.3) with fixed-size storage
// and bounded iterations.
//
//   minimise   1/2 f^T W f + 1/2 s^T Q s        (W = diag(w) > 0 power proxy, Q = diag(1/eps))
//   subject to B f - s = t,  lo <= f <= hi       (s = B f - t: the residual, unconstrained)
//
// Eliminating s leaves bounds only, so every box point is feasible (the warm start f0 clamped to
// the box is a valid first iterate) and every iterate is admissible: even an unconverged solve
// returns thrusts inside their limits. For a working set (variables held at a bound) the minimiser
// over the free set F is, with nu = -Q (B f - t) the residual price,
//   M nu = t - B_A f_A,   M = B_F W_F^-1 B_F^T + diag(eps)   (3x3, symmetric positive definite)
//   f_F = W_F^-1 B_F^T nu,
// and the bound multipliers are g_i = w_i f_i - (B^T nu)_i (>= 0 at a lower bound, <= 0 at an
// upper bound at the optimum). With eps small the solution is the exact minimum-power solution
// whenever t is attainable (residual = -eps .* nu), and the eps-weighted least-squares residual
// otherwise.
#pragma once

#include <array>
#include <cstddef>

#include "firmware/allocation/thruster_config.hpp"

namespace dp::allocation {

struct PowerQpProblem {
  Eigen::Matrix<double, 3, static_cast<int>(kMaxVariables)> b{
      Eigen::Matrix<double, 3, static_cast<int>(kMaxVariables)>::Zero()};
  std::array<double, kMaxVariables> w{};  ///< > 0
  std::array<double, kMaxVariables> lo{};
  std::array<double, kMaxVariables> hi{};  ///< >= lo (lo == hi fixes the variable)
  std::array<double, kMaxVariables> f0{};  ///< warm start (clamped to the box)
  std::size_t n{0};
  Vector3 t{Vector3::Zero()};
  Vector3 eps{Vector3::Constant(1.0e-9)};  ///< > 0
};

struct PowerQpResult {
  std::array<double, kMaxVariables> f{};
  Vector3 nu{Vector3::Zero()};
  int iterations{0};
  bool converged{false};
};

/// Solves the problem above. O(max_iterations * n): each iteration is one pass over the
/// variables plus a 3x3 Cholesky solve. Requires the stated preconditions (the allocator
/// guarantees them); no allocation, no exceptions.
[[nodiscard]] PowerQpResult solve_power_qp(const PowerQpProblem& p, int max_iterations) noexcept;

}  // namespace dp::allocation
