// The project's one angle vocabulary (firmware/math/angles.hpp): interval ends, exactness inside
// the interval, and the rounding corner of wrap_to_two_pi.
#include "firmware/math/angles.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "firmware/math/planar_frames.hpp"

namespace dp {
namespace {

TEST(WrapToPi, HalfOpenIntervalMinusPiExcluded) {
  EXPECT_EQ(wrap_to_pi(kPi), kPi);
  EXPECT_EQ(wrap_to_pi(-kPi), kPi);
  EXPECT_EQ(wrap_to_pi(0.0), 0.0);
  EXPECT_NEAR(wrap_to_pi(3.0 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_to_pi(-0.5 - 4.0 * kPi), -0.5, 1e-12);
  EXPECT_NEAR(wrap_to_pi(kPi + 0.25), -kPi + 0.25, 1e-12);
}

TEST(WrapToPi, ExactInsideTheInterval) {
  // An angle already in (-pi, pi] comes back bit for bit (the old fmod(a + pi) - pi did not).
  for (double a = -3.14159; a <= kPi; a += 0.0137) {
    EXPECT_EQ(wrap_to_pi(a), a) << a;
  }
}

TEST(WrapToTwoPi, HalfOpenIntervalTwoPiExcluded) {
  EXPECT_EQ(wrap_to_two_pi(0.0), 0.0);
  EXPECT_EQ(wrap_to_two_pi(kTwoPi), 0.0);
  EXPECT_NEAR(wrap_to_two_pi(-0.5), kTwoPi - 0.5, 1e-12);
  // The smallest negative angle plus 2 pi rounds to 2 pi: it must come back as 0, not 2 pi.
  const double tiny = -std::numeric_limits<double>::denorm_min();
  EXPECT_EQ(wrap_to_two_pi(tiny), 0.0);
  EXPECT_LT(wrap_to_two_pi(-1e-17), kTwoPi);
  for (double a = 0.0; a < kTwoPi; a += 0.0137) {
    EXPECT_EQ(wrap_to_two_pi(a), a) << a;
  }
}

TEST(Angles, NonFiniteStaysNonFinite) {
  EXPECT_TRUE(std::isnan(wrap_to_pi(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_TRUE(std::isnan(wrap_to_pi(std::numeric_limits<double>::infinity())));
  EXPECT_TRUE(std::isnan(wrap_to_two_pi(std::numeric_limits<double>::infinity())));
}

TEST(Angles, DegreeConversionRoundTrip) {
  EXPECT_DOUBLE_EQ(deg_from_rad(kPi), 180.0);
  EXPECT_DOUBLE_EQ(rad_from_deg(90.0), kPi / 2.0);
  EXPECT_DOUBLE_EQ(rad_from_deg(deg_from_rad(1.234)), 1.234);
}

TEST(PlanarFrames, RotationIsEq10) {
  // Heading 90 deg: body surge points east, body sway points south (x north, y east).
  const Matrix3 r = rotation_ned_from_body(kPi / 2.0);
  const Vector3 surge = r * Vector3{1.0, 0.0, 0.0};
  const Vector3 sway = r * Vector3{0.0, 1.0, 0.0};
  EXPECT_NEAR(surge.x(), 0.0, 1e-15);
  EXPECT_NEAR(surge.y(), 1.0, 1e-15);
  EXPECT_NEAR(sway.x(), -1.0, 1e-15);
  EXPECT_NEAR(sway.y(), 0.0, 1e-15);
  EXPECT_LT((r.transpose() * r - Matrix3::Identity()).norm(), 1e-15);
}

}  // namespace
}  // namespace dp
