// Fixed-size linear-algebra types and DOF indices of the 6-DOF plant. The 3-vectors, pi and
// degree conversion are the project's (firmware/math/).
#pragma once

#include <Eigen/Dense>

#include "firmware/math/angles.hpp"
#include "firmware/math/planar_frames.hpp"

namespace dp::plant {

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

// DOF order of eta = [x y z phi theta psi] and nu = [u v w p q r] (Fossen 2021, Table 2.1).
enum Dof : int { kSurge = 0, kSway = 1, kHeave = 2, kRoll = 3, kPitch = 4, kYaw = 5 };

}  // namespace dp::plant
