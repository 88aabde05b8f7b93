// Horizontal-plane (3-DOF) frames and the vector types of the whole project.
//
// Frames (paper Sec. 2, Fig. 1; Fossen 2021, Ch. 2):
//   NED (n-frame): x north (m), y east (m), psi heading (rad), clockwise from north seen from
//   above. Generalised position eta = [x, y, psi].
//   Body (b-frame) at the CO: x forward (surge), y starboard (sway), z down; generalised
//   velocity nu = [u (m/s), v (m/s), r (rad/s, clockwise positive)].
//   Generalised force tau = [X (N), Y (N), N (N m)] in body axes (eq. 9, 18).
// Kinematics: eta_dot = R(psi) nu with R of eq. (10).
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace dp {

// Fixed-size Eigen types only (no heap): the firmware rules.
using Vector2 = Eigen::Matrix<double, 2, 1>;
using Vector3 = Eigen::Matrix<double, 3, 1>;
using Matrix3 = Eigen::Matrix<double, 3, 3>;

/// R(psi) of eq. (10): body to NED rotation about the down axis. O(1).
[[nodiscard]] inline Matrix3 rotation_ned_from_body(double heading_rad) noexcept {
  const double c = std::cos(heading_rad);
  const double s = std::sin(heading_rad);
  Matrix3 rot;
  rot << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return rot;
}

}  // namespace dp
