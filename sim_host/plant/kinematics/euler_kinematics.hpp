// 6-DOF kinematics eta_dot = J_Theta(eta) nu with zyx Euler angles (Fossen 2021, Sec. 2.2.1,
// eqs. 2.18, 2.29, 2.40). The paper's eq. (3) has sign typos; this is Fossen's matrix.
#pragma once

#include <stdexcept>

#include "sim_host/plant/core/types.hpp"

namespace dp::plant {

// Raised when |theta| is within kSingularPitchMargin of 90 deg, where T(Theta) of the zyx
// convention has a 1/cos(theta) singularity (Fossen 2021, eq. 2.41).
class SingularAttitudeError : public std::domain_error {
 public:
  explicit SingularAttitudeError(double pitch_rad);
  double pitch_rad() const { return pitch_rad_; }

 private:
  double pitch_rad_;
};

inline constexpr double kSingularPitchMarginRad = 1e-6;

// R_b^n(Theta): body-to-NED rotation, Theta = [phi theta psi].
Matrix3 rotation_zyx(const Vector3& roll_pitch_yaw_rad);

// T(Theta): body angular rates to Euler-angle rates. Throws SingularAttitudeError.
Matrix3 attitude_transform_zyx(const Vector3& roll_pitch_yaw_rad);

// J_Theta(eta) = blockdiag(R, T). Throws SingularAttitudeError.
Matrix6 kinematics_jacobian(const Vector6& eta);

// eta_dot = J_Theta(eta) nu without forming the 6x6 matrix. Throws SingularAttitudeError.
Vector6 eta_rate(const Vector6& eta, const Vector6& nu);

// Skew-symmetric cross-product matrix S(a) with S(a) b = a x b.
Matrix3 skew(const Vector3& a);

}  // namespace dp::plant
