// Rotation matrix and J_Theta (Fossen 2021, Sec. 2.2.1) checks.
#include <gtest/gtest.h>

#include <random>

#include "sim_host/plant/kinematics/euler_kinematics.hpp"

namespace dp::plant {
namespace {

TEST(Kinematics, RotationIsOrthonormalWithUnitDeterminant) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> a(-kPi, kPi), b(-1.5, 1.5);
  for (int k = 0; k < 200; ++k) {
    const Vector3 rpy(a(rng), b(rng), a(rng));
    const Matrix3 r = rotation_zyx(rpy);
    EXPECT_LT((r.transpose() * r - Matrix3::Identity()).norm(), 1e-12);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
  }
}

TEST(Kinematics, RotationMatchesElementaryRotationsZyx) {
  const Vector3 rpy(0.3, -0.2, 1.1);
  const Matrix3 expected = (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
                               .toRotationMatrix();
  EXPECT_LT((rotation_zyx(rpy) - expected).norm(), 1e-12);
}

// If Theta_dot = T(Theta) omega, then R_dot = R S(omega): the Euler-angle rates must move R as
// the body rates do. Checked by central finite differences of the attitude.
TEST(Kinematics, AttitudeTransformConsistentWithFiniteDifferences) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> a(-kPi, kPi), b(-1.3, 1.3), w(-0.5, 0.5);
  const double h = 1e-6;
  for (int k = 0; k < 100; ++k) {
    const Vector3 rpy(a(rng), b(rng), a(rng));
    const Vector3 omega(w(rng), w(rng), w(rng));
    const Vector3 rate = attitude_transform_zyx(rpy) * omega;
    const Matrix3 r_dot_fd =
        (rotation_zyx(rpy + h * rate) - rotation_zyx(rpy - h * rate)) / (2.0 * h);
    const Matrix3 r_dot = rotation_zyx(rpy) * skew(omega);
    EXPECT_LT((r_dot_fd - r_dot).norm(), 1e-7) << "case " << k;
  }
}

TEST(Kinematics, JacobianIsBlockDiagonalRAndT) {
  Vector6 eta;
  eta << 10.0, -5.0, 0.5, 0.05, -0.03, 2.0;
  Vector6 nu;
  nu << 1.0, 0.5, 0.1, 0.01, 0.02, 0.03;
  const Matrix6 j = kinematics_jacobian(eta);
  EXPECT_LT((j * nu - eta_rate(eta, nu)).norm(), 1e-14);
  EXPECT_EQ((j.topRightCorner<3, 3>().norm()), 0.0);
  EXPECT_EQ((j.bottomLeftCorner<3, 3>().norm()), 0.0);
}

TEST(Kinematics, SingularPitchIsRefusedWithClearError) {
  const Vector3 rpy(0.0, 0.5 * kPi, 0.0);
  try {
    (void)attitude_transform_zyx(rpy);
    FAIL() << "expected SingularAttitudeError";
  } catch (const SingularAttitudeError& e) {
    EXPECT_NE(std::string(e.what()).find("90 deg"), std::string::npos) << e.what();
    EXPECT_NEAR(e.pitch_rad(), 0.5 * kPi, 1e-12);
  }
  EXPECT_THROW((void)attitude_transform_zyx(Vector3(0.1, -0.5 * kPi, 0.2)), SingularAttitudeError);
  EXPECT_NO_THROW((void)attitude_transform_zyx(Vector3(0.0, 1.5, 0.0)));
}

}  // namespace
}  // namespace dp::plant
