// Frames, units and small vocabulary types of the control core.
//
// Frames (paper Sec. 2, Fig. 1; Fossen 2011):
//   NED (n-frame): x north (m), y east (m), psi heading (rad), measured clockwise from north seen
//   from above (positive from north towards east). Generalised position eta = [x, y, psi].
//   Body (b-frame): u surge (m/s, forward), v sway (m/s, starboard), r yaw rate (rad/s,
//   clockwise positive). Generalised velocity nu = [u, v, r].
//   Generalised force tau = [X (N), Y (N), N (N m)] in body axes (eq. 9, 18).
// Kinematics: eta_dot = R(psi) nu with R of eq. (10).
#pragma once

#include <Eigen/Core>

#include "firmware/math/angles.hpp"
#include "firmware/math/planar_frames.hpp"

namespace dp::control {

/// S v with S = [[0,-1,0],[1,0,0],[0,0,0]], the generator of R: dR/dt = R S r. O(1).
[[nodiscard]] inline Vector3 skew_z(const Vector3& v) noexcept {
  return Vector3{-v.y(), v.x(), 0.0};
}

/// S A for a 3x3 A (rows: -A.row(1), A.row(0), 0). O(1).
[[nodiscard]] inline Matrix3 skew_z(const Matrix3& a) noexcept {
  Matrix3 out;
  out.row(0) = -a.row(1);
  out.row(1) = a.row(0);
  out.row(2).setZero();
  return out;
}

/// True if every entry is finite. O(size).
template <typename Derived>
[[nodiscard]] bool all_finite(const Eigen::MatrixBase<Derived>& m) noexcept {
  return m.allFinite();
}

/// Generalised force limits (paper Table 3): |tau_i| <= max_abs(i), all > 0.
struct ThrustLimits {
  Vector3 max_abs{Vector3::Zero()};  ///< [surge_N, sway_N, yaw_Nm]
};

}  // namespace dp::control
