#include "sim_host/plant/kinematics/euler_kinematics.hpp"

#include <cmath>
#include <string>

namespace dp::plant {

SingularAttitudeError::SingularAttitudeError(double pitch_rad)
    : std::domain_error("pitch angle theta = " + std::to_string(pitch_rad * kDegPerRad) +
                        " deg is at the +-90 deg singularity of the zyx Euler-angle "
                        "transform T(Theta) (Fossen 2021, eq. 2.41); use quaternions for such "
                        "attitudes"),
      pitch_rad_(pitch_rad) {}

Matrix3 rotation_zyx(const Vector3& roll_pitch_yaw_rad) {
  const Vector3& rpy = roll_pitch_yaw_rad;
  const double cphi = std::cos(rpy[0]), sphi = std::sin(rpy[0]);
  const double cth = std::cos(rpy[1]), sth = std::sin(rpy[1]);
  const double cpsi = std::cos(rpy[2]), spsi = std::sin(rpy[2]);
  Matrix3 r;
  r << cpsi * cth, -spsi * cphi + cpsi * sth * sphi, spsi * sphi + cpsi * cphi * sth,  //
      spsi * cth, cpsi * cphi + sphi * sth * spsi, -cpsi * sphi + sth * spsi * cphi,   //
      -sth, cth * sphi, cth * cphi;
  return r;
}

Matrix3 attitude_transform_zyx(const Vector3& roll_pitch_yaw_rad) {
  const Vector3& rpy = roll_pitch_yaw_rad;
  const double cth = std::cos(rpy[1]);
  if (std::abs(cth) < kSingularPitchMarginRad) {
    throw SingularAttitudeError(rpy[1]);
  }
  const double cphi = std::cos(rpy[0]), sphi = std::sin(rpy[0]);
  const double tth = std::tan(rpy[1]);
  Matrix3 t;
  t << 1.0, sphi * tth, cphi * tth,  //
      0.0, cphi, -sphi,              //
      0.0, sphi / cth, cphi / cth;
  return t;
}

Matrix6 kinematics_jacobian(const Vector6& eta) {
  const Vector3 rpy = eta.tail<3>();
  Matrix6 j = Matrix6::Zero();
  j.topLeftCorner<3, 3>() = rotation_zyx(rpy);
  j.bottomRightCorner<3, 3>() = attitude_transform_zyx(rpy);
  return j;
}

Vector6 eta_rate(const Vector6& eta, const Vector6& nu) {
  const Vector3 rpy = eta.tail<3>();
  Vector6 out;
  out.head<3>() = rotation_zyx(rpy) * nu.head<3>();
  out.tail<3>() = attitude_transform_zyx(rpy) * nu.tail<3>();
  return out;
}

Matrix3 skew(const Vector3& a) {
  Matrix3 s;
  s << 0.0, -a[2], a[1],  //
      a[2], 0.0, -a[0],   //
      -a[1], a[0], 0.0;
  return s;
}

}  // namespace dp::plant
