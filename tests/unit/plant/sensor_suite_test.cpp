// Sensors: GNSS antenna lever arms under roll/pitch, rates, bias and noise statistics, seeding.
#include <gtest/gtest.h>

#include <cmath>

#include "plant_test_support.hpp"
#include "sim_host/plant/kinematics/euler_kinematics.hpp"
#include "sim_host/plant/sensors/sensor_suite.hpp"

namespace dp::plant {
namespace {

SensorSuiteConfig noise_free() {
  SensorSuiteConfig c;
  c.datum = {60.0, 2.5};
  GnssConfig g;
  g.id = "gnss1";
  g.rate_hz = 1.0;
  g.lever_arm_m = Vector3(20.0, -3.0, -16.0);
  c.gnss.push_back(g);
  GyroConfig y;
  y.id = "gyro1";
  y.rate_hz = 10.0;
  y.bias_rad = 0.01;
  c.gyro.push_back(y);
  c.mru.push_back({"mru1", 10.0, 0.0, 0.0, 0.0});
  c.rate_of_turn = {true, 10.0, 0.0, 0.0};
  c.anemometer = {true, 1.0, Vector3(18.0, 0.0, -22.0), 0.0, 0.0};
  return c;
}

TEST(FlatEarth, OneKilometreNorthAndEast) {
  const auto ll = flat_earth_to_geodetic({60.0, 2.5}, 1000.0, 1000.0);
  // WGS-84 at 60 N: 1 deg latitude = 111412 m, 1 deg longitude = 55800 m.
  EXPECT_NEAR((ll.latitude_deg - 60.0) * 111412.0, 1000.0, 1.0);
  EXPECT_NEAR((ll.longitude_deg - 2.5) * 55800.0, 1000.0, 2.0);
}

// Anywhere on Earth (issue 14): the southern hemisphere, and across the 180 deg meridian the
// longitude wraps into [-180, 180) (the range of PGN 129025's field) instead of passing 180.
TEST(FlatEarth, SouthernHemisphereAndAcrossTheAntimeridian) {
  const auto s = flat_earth_to_geodetic({-33.86, 151.21}, -1000.0, 1000.0);
  EXPECT_LT(s.latitude_deg, -33.86);
  EXPECT_NEAR((s.latitude_deg + 33.86) * 110920.0, -1000.0, 1.0);  // 1 deg lat at 33.9 S
  EXPECT_NEAR((s.longitude_deg - 151.21) * 92536.0, 1000.0, 1.0);  // 1 deg lon at 33.9 S
  // 65 N, 4.72 m west of the meridian (1e-4 deg): 20 m east is 15.28 m past it.
  const auto e = flat_earth_to_geodetic({65.0, 179.9999}, 0.0, 20.0);
  EXPECT_LT(e.longitude_deg, -179.999);
  EXPECT_GE(e.longitude_deg, -180.0);
  EXPECT_NEAR((e.longitude_deg + 180.0) * 47175.5, 20.0 - 4.71755, 0.01);  // 1 deg lon at 65 N
  const auto w = flat_earth_to_geodetic({65.0, -179.9999}, 0.0, -20.0);
  EXPECT_GT(w.longitude_deg, 179.999);
  EXPECT_LT(w.longitude_deg, 180.0);
}

TEST(SensorSuite, GnssAntennaMovesWithRollAndPitch) {
  SensorSuite suite(noise_free(), 1);
  Vector6 eta = Vector6::Zero();
  eta << 10.0, 20.0, 0.0, 5.0 * kRadPerDeg, -2.0 * kRadPerDeg, 30.0 * kRadPerDeg;
  SensorSamples out;
  suite.sample(0.0, eta, Vector6::Zero(), WindField(), out);
  ASSERT_EQ(out.gnss.size(), 1u);
  const Vector3 p = eta.head<3>() + rotation_zyx(eta.tail<3>()) * Vector3(20.0, -3.0, -16.0);
  const auto expected = flat_earth_to_geodetic({60.0, 2.5}, p[0], p[1]);
  EXPECT_NEAR(out.gnss[0].latitude_deg, expected.latitude_deg, 1e-12);
  EXPECT_NEAR(out.gnss[0].longitude_deg, expected.longitude_deg, 1e-12);
  // Roll alone moves the antenna (y = -3 m, 16 m up) sideways: y' = -3 cos(phi) + 16 sin(phi).
  Vector6 rolled = Vector6::Zero();
  rolled[kRoll] = 5.0 * kRadPerDeg;
  SensorSuite upright_suite(noise_free(), 1), rolled_suite(noise_free(), 1);
  SensorSamples a, b;
  upright_suite.sample(0.0, Vector6::Zero(), Vector6::Zero(), WindField(), a);
  rolled_suite.sample(0.0, rolled, Vector6::Zero(), WindField(), b);
  const double de_m = (b.gnss[0].longitude_deg - a.gnss[0].longitude_deg) * 55800.0;
  const double phi = 5.0 * kRadPerDeg;
  EXPECT_NEAR(de_m, -3.0 * std::cos(phi) + 16.0 * std::sin(phi) + 3.0, 0.01);
}

TEST(SensorSuite, RatesBiasAndApparentWind) {
  SensorSuite suite(noise_free(), 1);
  Vector6 eta = Vector6::Zero();
  eta[kYaw] = 0.5;
  Vector6 nu = Vector6::Zero();
  nu[kSurge] = 2.0;
  WindConditions wc;
  wc.mean_speed_m_s = 10.0;
  wc.from_direction_rad = 0.5 + 0.5 * kPi;  // from starboard beam
  const WindField wind(wc, 1);
  SensorSamples out;
  for (int k = 0; k <= 200; ++k) suite.sample(0.05 * k, eta, nu, wind, out);  // 10 s
  EXPECT_EQ(out.gnss.size(), 11u);
  EXPECT_EQ(out.gyro.size(), 101u);
  EXPECT_EQ(out.mru.size(), 101u);
  EXPECT_NEAR(out.gyro[0].heading_rad, 0.51, 1e-12);
  ASSERT_FALSE(out.anemometer.empty());
  // At the masthead (22 m) the beam wind is 10 (22/10)^0.11 m/s; the 2 m/s headway adds a head
  // component, so the apparent wind comes from forward of the beam.
  const double uw = 10.0 * std::pow(2.2, 0.11);
  EXPECT_NEAR(out.anemometer[0].apparent_speed_m_s, std::hypot(uw, 2.0), 1e-6);
  EXPECT_NEAR(out.anemometer[0].apparent_angle_rad, std::atan2(uw, 2.0), 1e-6);
}

TEST(SensorSuite, NoiseStatisticsAndSeeding) {
  SensorSuiteConfig c = noise_free();
  c.gyro[0].noise_std_rad = 0.002;
  c.gyro[0].bias_rad = 0.0;
  auto collect = [&](std::uint64_t seed) {
    SensorSuite s(c, seed);
    SensorSamples out;
    Vector6 eta = Vector6::Zero();
    eta[kYaw] = 1.0;
    for (int k = 0; k < 20000; ++k) s.sample(0.1 * k, eta, Vector6::Zero(), WindField(), out);
    return out.gyro;
  };
  const auto a = collect(5), b = collect(5), d = collect(6);
  double mean = 0.0, var = 0.0;
  for (const auto& s : a) mean += s.heading_rad - 1.0;
  mean /= static_cast<double>(a.size());
  for (const auto& s : a) var += (s.heading_rad - 1.0 - mean) * (s.heading_rad - 1.0 - mean);
  var /= static_cast<double>(a.size());
  EXPECT_NEAR(mean, 0.0, 1e-4);
  EXPECT_NEAR(std::sqrt(var), 0.002, 0.0001);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a[k].heading_rad, b[k].heading_rad);
  EXPECT_NE(a[10].heading_rad, d[10].heading_rad);
}

}  // namespace
}  // namespace dp::plant
