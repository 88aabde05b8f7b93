#include "firmware/estimation/geodesy.hpp"

#include <gtest/gtest.h>

namespace {

using dp::kPi;
using dp::Status;
using dp::Vector2;
using dp::Vector3;
using dp::estimation::LocalFrame;

TEST(Geodesy, FlatEarthDistancesMatchWgs84Radii) {
  LocalFrame f;
  ASSERT_EQ(f.init(60.0 * dp::kRadPerDeg, 5.0 * dp::kRadPerDeg), Status::kOk);
  // 1 arc-minute of latitude at 60 deg N: R_M = a (1 - e^2) / (1 - e^2 sin^2 60)^1.5 = 6383454 m
  // (WGS-84 a = 6378137 m, e^2 = 6.69438e-3) -> 1856.87 m.
  const Vector2 p = f.to_ned((60.0 + 1.0 / 60.0) * dp::kRadPerDeg, 5.0 * dp::kRadPerDeg);
  EXPECT_NEAR(p.x(), 1856.87, 0.01);
  EXPECT_NEAR(p.y(), 0.0, 1e-9);
  // 1 arc-minute of longitude at 60 deg N: R_N cos 60 = 6394209 m * 0.5 -> 930.00 m.
  const Vector2 q = f.to_ned(60.0 * dp::kRadPerDeg, (5.0 + 1.0 / 60.0) * dp::kRadPerDeg);
  EXPECT_NEAR(q.y(), 930.00, 0.01);
  EXPECT_EQ(f.init(std::nan(""), 0.0), Status::kInvalidArgument);
  EXPECT_EQ(f.init(1.56, 0.0), Status::kInvalidArgument);  // > 89 deg
}

// Anywhere on Earth (issue 14): a southern-hemisphere origin, and an origin next to the 180 deg
// meridian, where a fix east of it arrives as a longitude near -180 deg.
TEST(Geodesy, SouthernHemisphereAndAcrossTheAntimeridian) {
  LocalFrame f;
  ASSERT_EQ(f.init(-33.86 * dp::kRadPerDeg, 151.21 * dp::kRadPerDeg), Status::kOk);
  const Vector2 s = f.to_ned(-33.87 * dp::kRadPerDeg, 151.22 * dp::kRadPerDeg);
  EXPECT_NEAR(s.x(), -0.01 * 110919.86, 0.5);  // 1 deg of latitude at 33.86 S, m
  EXPECT_NEAR(s.y(), 0.01 * 92536.07, 0.5);    // 1 deg of longitude at 33.86 S, m
  ASSERT_EQ(f.init(65.0 * dp::kRadPerDeg, 179.9999 * dp::kRadPerDeg), Status::kOk);
  const Vector2 e = f.to_ned(65.0 * dp::kRadPerDeg, -179.9997 * dp::kRadPerDeg);
  EXPECT_NEAR(e.y(), 4e-4 * 47175.53, 0.01);  // 18.87 m east, across the meridian
  const Vector2 w = f.to_ned(65.0 * dp::kRadPerDeg, 179.9998 * dp::kRadPerDeg);
  EXPECT_NEAR(w.y(), -1e-4 * 47175.53, 0.01);
  EXPECT_EQ(f.init(0.0, 181.0 * dp::kRadPerDeg), Status::kInvalidArgument);
}

TEST(Geodesy, LeverArmUsesHeadingRollAndPitch) {
  // Antenna 10 m forward of the CO, heading east: the antenna is 10 m east of the CO.
  const Vector2 co = dp::estimation::lever_arm_correct(Vector2{0.0, 10.0}, Vector3{10.0, 0.0, 0.0},
                                                       0.0, 0.0, kPi / 2.0);
  EXPECT_NEAR(co.norm(), 0.0, 1e-12);
  // Mast top 20 m above the CO (z = -20), rolled 5 deg to starboard, heading north: the antenna
  // moves 20 sin(5 deg) = 1.743 m to starboard (east).
  const double roll = 5.0 * dp::kRadPerDeg;
  const Vector2 c2 = dp::estimation::lever_arm_correct(Vector2{0.0, 20.0 * std::sin(roll)},
                                                       Vector3{0.0, 0.0, -20.0}, roll, 0.0, 0.0);
  EXPECT_NEAR(c2.norm(), 0.0, 1e-12);
  // Pitched bow-up 3 deg: a mast-top antenna moves aft by 20 sin(3 deg).
  const double pitch = 3.0 * dp::kRadPerDeg;
  const Vector2 c3 = dp::estimation::lever_arm_correct(Vector2{-20.0 * std::sin(pitch), 0.0},
                                                       Vector3{0.0, 0.0, -20.0}, 0.0, pitch, 0.0);
  EXPECT_NEAR(c3.norm(), 0.0, 1e-12);
}

}  // namespace
