// Shared types of firmware/estimation. Frames (Fossen 2021, Ch. 2):
//   NED local frame: x north, y east (m), psi heading clockwise from north (rad, (-pi, pi],
//   dp::wrap_to_pi). body frame: x forward, y starboard, z down; velocities nu = [u v r] (m/s, m/s,
//   rad/s) and forces tau = [X Y N] (N, N, N m) are in the body frame; the bias b is in NED (Fossen
//   and Strand 1999).
#pragma once

#include <cmath>
#include <numbers>

#include <Eigen/Core>

#include "firmware/math/angles.hpp"
#include "firmware/math/planar_frames.hpp"

namespace dp::estimation {}  // namespace dp::estimation
