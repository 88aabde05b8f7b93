// Fixed-size linear-algebra types and DOF indices shared by the plant.
#pragma once

#include <Eigen/Dense>

namespace dp::plant {

using Vector3 = Eigen::Matrix<double, 3, 1>;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix3 = Eigen::Matrix<double, 3, 3>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

// DOF order of eta = [x y z phi theta psi] and nu = [u v w p q r] (Fossen 2021, Table 2.1).
enum Dof : int { kSurge = 0, kSway = 1, kHeave = 2, kRoll = 3, kPitch = 4, kYaw = 5 };

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;

// Wraps an angle to [-pi, pi).
double wrap_to_pi(double angle_rad);
// Wraps an angle to [0, 2 pi).
double wrap_to_two_pi(double angle_rad);

}  // namespace dp::plant
