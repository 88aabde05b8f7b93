// The 3-DOF control model of paper eqs. (9)-(19):
//   eta_dot = R(psi) nu,   M nu_dot + D nu = u   (u = tau_total = tau + tau_env - mu, eq. 9)
// with a general (not necessarily diagonal) M: nu_dot = A nu + B u, A = -M^-1 D, B = M^-1, so
// eq. (15) is the special case of diagonal M. Frames and units: see frames.hpp.
#pragma once

#include "firmware/control/frames.hpp"
#include "hal/base/status.hpp"

namespace dp::control {

class ControlModel {
 public:
  /// Validates M (finite, positive definite: x^T M x > 0 for all x != 0) and D (finite) and
  /// precomputes M^-1 and A. On failure nothing changes and kInvalidArgument is returned. O(1).
  [[nodiscard]] Status init(const Matrix3& mass, const Matrix3& damping) noexcept;

  [[nodiscard]] bool valid() const noexcept { return valid_; }
  [[nodiscard]] const Matrix3& mass() const noexcept { return mass_; }
  [[nodiscard]] const Matrix3& damping() const noexcept { return damping_; }
  /// B = M^-1 (input matrix of the velocity dynamics).
  [[nodiscard]] const Matrix3& mass_inv() const noexcept { return mass_inv_; }
  /// A = -M^-1 D (drift matrix of the velocity dynamics).
  [[nodiscard]] const Matrix3& drift() const noexcept { return drift_; }

  /// nu_dot = A nu + B u. O(1).
  [[nodiscard]] Vector3 nu_dot(const Vector3& nu, const Vector3& u) const noexcept {
    return drift_ * nu + mass_inv_ * u;
  }

 private:
  Matrix3 mass_{Matrix3::Identity()};
  Matrix3 damping_{Matrix3::Zero()};
  Matrix3 mass_inv_{Matrix3::Identity()};
  Matrix3 drift_{Matrix3::Zero()};
  bool valid_{false};
};

}  // namespace dp::control
