// Angles: the one definition of pi, degree conversion and wrapping for the whole project
// (firmware, HAL users, plant, SIL tools and tests).
//
// Convention: headings and angle errors are wrapped to (-pi, pi] (wrap_to_pi), directions that
// are naturally one-sided (thruster azimuth on the bus, heading on a display) to [0, 2 pi)
// (wrap_to_two_pi). Both are exact for an angle already inside their interval: it comes back
// unchanged, bit for bit (std::remainder and std::fmod do not round).
#pragma once

#include <cmath>
#include <numbers>

namespace dp {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;
inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;

/// Wraps an angle to (-pi, pi]. Non-finite in, non-finite out. O(1).
[[nodiscard]] inline double wrap_to_pi(double angle_rad) noexcept {
  double wrapped = std::remainder(angle_rad, kTwoPi);  // in [-pi, pi]
  if (wrapped <= -kPi) {
    wrapped += kTwoPi;  // -pi belongs to the other end of the half-open interval
  }
  return wrapped;
}

/// Wraps an angle to [0, 2 pi). Non-finite in, non-finite out. O(1).
[[nodiscard]] inline double wrap_to_two_pi(double angle_rad) noexcept {
  double wrapped = std::fmod(angle_rad, kTwoPi);  // exact, in (-2 pi, 2 pi), sign of the input
  if (wrapped < 0.0) {
    wrapped += kTwoPi;
  }
  // A tiny negative remainder plus 2 pi rounds to 2 pi, which is the same direction as 0.
  if (wrapped >= kTwoPi) {
    wrapped = 0.0;
  }
  return wrapped;
}

/// Degrees from radians and back. O(1).
[[nodiscard]] constexpr double deg_from_rad(double angle_rad) noexcept {
  return angle_rad * kDegPerRad;
}
[[nodiscard]] constexpr double rad_from_deg(double angle_deg) noexcept {
  return angle_deg * kRadPerDeg;
}

}  // namespace dp
