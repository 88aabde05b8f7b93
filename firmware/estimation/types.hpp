// Shared types of firmware/estimation. Frames (Fossen 2021, Ch. 2):
//   NED local frame: x north, y east (m), psi heading clockwise from north (rad, [-pi, pi)).
//   body frame: x forward, y starboard, z down; velocities nu = [u v r] (m/s, m/s, rad/s) and
//   forces tau = [X Y N] (N, N, N m) are in the body frame; the bias b is in NED (Fossen and
//   Strand 1999).
#pragma once

#include <cmath>
#include <numbers>

#include <Eigen/Core>

namespace dp::estimation {

using Vector2 = Eigen::Matrix<double, 2, 1>;
using Vector3 = Eigen::Matrix<double, 3, 1>;
using Matrix3 = Eigen::Matrix<double, 3, 3>;

inline constexpr double kPi = std::numbers::pi;

/// Wraps an angle to [-pi, pi). O(1).
[[nodiscard]] inline double wrap_pi(double a) noexcept {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0.0) {
    a += 2.0 * kPi;
  }
  return a - kPi;
}

/// R(psi) of paper eq. (10): body -> NED rotation about z. O(1).
[[nodiscard]] inline Matrix3 rotation_z(double psi_rad) noexcept {
  const double c = std::cos(psi_rad);
  const double s = std::sin(psi_rad);
  Matrix3 r;
  r << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return r;
}

}  // namespace dp::estimation
