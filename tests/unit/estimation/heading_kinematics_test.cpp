// The heading kinematics feed-forward (EstimatorConfig::heading_kinematics_time_constant_s,
// issue 12): roll and pitch oscillating a quarter period apart (coning) turn the Euler heading
// at the mean rate of theta_dot tan(phi) / cos(theta) = -A B w / 2 for roll A sin(wt) and pitch
// B cos(wt); the estimator hands that rate to the observer and the controller as the yaw load
// D [0 0 delta]' (its rate term M [0 0 delta_dot]' settles to zero). Off (0) gives no load;
// without an attitude the load decays; a time constant below two periods is refused.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/estimation/estimator.hpp"
#include "firmware/vessel/default_vessel.hpp"

namespace dp::estimation {
namespace {

constexpr double kRollAmp = 0.06, kPitchAmp = 0.03, kOmega = 0.74;  // rad, rad, rad/s

// The last output; `mean_load` (if given) gets tau_kinematics averaged over the last
// `average_last` periods.
EstimatorOutput run(const EstimatorConfig& cfg, int periods, int attitude_until = 1 << 30,
                    int average_last = 0, Vector3* mean_load = nullptr) {
  Estimator e;
  EXPECT_EQ(e.init(cfg), Status::kOk);
  EstimatorOutput out;
  const double h = cfg.observer.period_s;
  const auto h_ns = static_cast<TimeNs>(std::llround(h * 1e9));
  for (int k = 0; k < periods; ++k) {
    EstimatorInput in;
    in.now_ns = k * h_ns;
    const double wiggle = (k % 2 == 0 ? 1.0 : -1.0) * 1e-9;
    for (std::size_t r = 0; r < cfg.position_count; ++r) {
      in.position[r] =
          PositionFix{true, in.now_ns, cfg.origin_lat_rad + wiggle, cfg.origin_lon_rad - wiggle};
    }
    for (std::size_t r = 0; r < cfg.heading_count; ++r) {
      in.heading[r] = HeadingMeasurement{true, in.now_ns, wiggle};
    }
    const double t = static_cast<double>(k) * h;
    in.attitude_valid = k < attitude_until;
    in.roll_rad = kRollAmp * std::sin(kOmega * t);
    in.pitch_rad = kPitchAmp * std::cos(kOmega * t);
    EXPECT_EQ(e.step(in, out), Status::kOk);
    if (mean_load != nullptr && k >= periods - average_last) {
      *mean_load += out.tau_kinematics / average_last;
    }
  }
  return out;
}

TEST(HeadingKinematics, ConingGivesTheYawLoadOfItsMeanHeadingRate) {
  EstimatorConfig cfg;
  ASSERT_EQ(vessel::default_vessel_estimator_config(cfg), Status::kOk);
  cfg.heading_kinematics_time_constant_s = 2.0;
  // Averaged over five wave periods (the filter leaves part of the 2 w ripple).
  const int per_wave = static_cast<int>(std::lround(2.0 * kPi / kOmega / cfg.observer.period_s));
  Vector3 load = Vector3::Zero();
  (void)run(cfg, 600, 1 << 30, 5 * per_wave, &load);
  const double delta = -kRollAmp * kPitchAmp * kOmega / 2.0;  // rad/s, small-angle mean
  const Vector3 expected = cfg.observer.damping.col(2) * delta;
  EXPECT_NEAR(load.z(), expected.z(), 0.05 * std::abs(expected.z()));
  EXPECT_LT(load.z(), 0.0);
}

TEST(HeadingKinematics, OffGivesNoLoadAndWithoutAttitudeItDecays) {
  EstimatorConfig cfg;
  ASSERT_EQ(vessel::default_vessel_estimator_config(cfg), Status::kOk);
  cfg.heading_kinematics_time_constant_s = 0.0;
  EXPECT_EQ(run(cfg, 300).tau_kinematics, Vector3::Zero());
  cfg.heading_kinematics_time_constant_s = 2.0;
  const double on = std::abs(run(cfg, 300).tau_kinematics.z());
  ASSERT_GT(on, 0.0);
  // The attitude lost after 300 periods: 300 periods (15 time constants) later the load is gone.
  EXPECT_LT(std::abs(run(cfg, 600, 300).tau_kinematics.z()), 1e-3 * on);
  const EstimatorOutput out = run(cfg, 300);
  EXPECT_NEAR((out.tau_env - out.tau_wind - out.bias_body).z(), out.tau_kinematics.z(), 1e-6);
}

TEST(HeadingKinematics, BadSettingsAreRefused) {
  EstimatorConfig cfg;
  ASSERT_EQ(vessel::default_vessel_estimator_config(cfg), Status::kOk);
  Estimator e;
  cfg.heading_kinematics_time_constant_s = 0.1;  // below two periods
  EXPECT_EQ(e.init(cfg), Status::kInvalidArgument);
  cfg.heading_kinematics_time_constant_s = -1.0;
  EXPECT_EQ(e.init(cfg), Status::kInvalidArgument);
  cfg.heading_kinematics_time_constant_s = 2.0;
  cfg.heading_kinematics_damping = 0.1;
  EXPECT_EQ(e.init(cfg), Status::kInvalidArgument);
  cfg.heading_kinematics_damping = 1.0;
  EXPECT_EQ(e.init(cfg), Status::kOk);
}

}  // namespace
}  // namespace dp::estimation
