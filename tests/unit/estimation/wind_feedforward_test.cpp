// The wind feed-forward low-pass (EstimatorConfig::wind_feedforward_time_constant_s): seeded
// with the first wind sample, the controller's wind force follows a later wind step as a
// first-order lag; 0 passes it at once; a negative time constant is refused.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/estimation/estimator.hpp"
#include "firmware/estimation/wind_model.hpp"
#include "firmware/vessel/default_vessel.hpp"

namespace dp::estimation {
namespace {

// Runs `periods` periods with fixes at the origin (tiny alternating offsets, so no reference is
// frozen), heading 0 and an apparent wind from starboard of 10 m/s, from period `step_at` on of
// `stepped_m_s`; returns the last EstimatorOutput.
EstimatorOutput run(const EstimatorConfig& cfg, int periods, int step_at = 1 << 30,
                    double stepped_m_s = 10.0) {
  Estimator e;
  EXPECT_EQ(e.init(cfg), Status::kOk);
  EstimatorOutput out;
  const auto h_ns = static_cast<TimeNs>(std::llround(cfg.observer.period_s * 1e9));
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
    in.wind_valid = true;
    in.wind_speed_m_s = k >= step_at ? stepped_m_s : 10.0;
    in.wind_angle_rad = kPi / 2.0;
    EXPECT_EQ(e.step(in, out), Status::kOk);
  }
  return out;
}

TEST(WindFeedForward, FollowsAWindStepAsAFirstOrderLag) {
  EstimatorConfig cfg;
  ASSERT_EQ(vessel::default_vessel_estimator_config(cfg), Status::kOk);
  WindModel w;
  ASSERT_EQ(w.init(cfg.wind), Status::kOk);
  const Vector3 force = w.force(10.0, kPi / 2.0);
  ASSERT_GT(std::abs(force.y()), 1e4);

  cfg.wind_feedforward_time_constant_s = 0.0;
  const EstimatorOutput direct = run(cfg, 5);
  EXPECT_NEAR(direct.tau_wind.y(), force.y(), 1e-9 * std::abs(force.y()));

  cfg.wind_feedforward_time_constant_s = 10.0;
  // Seeded with the first sample: no ramp from zero at start-up.
  const EstimatorOutput seeded = run(cfg, 5);
  EXPECT_NEAR(seeded.tau_wind.y(), force.y(), 1e-9 * std::abs(force.y()));
  // A step from 10 to 15 m/s after 50 periods, then 100 periods = one time constant.
  const Vector3 stepped = w.force(15.0, kPi / 2.0);
  const double h = cfg.observer.period_s;
  const int n = 100;
  const EstimatorOutput lagged = run(cfg, 50 + n, 50, 15.0);
  const double expected = 1.0 - std::pow(10.0 / (10.0 + h), n);  // about 1 - 1/e
  EXPECT_NEAR((lagged.tau_wind.y() - force.y()) / (stepped.y() - force.y()), expected, 1e-9);
  EXPECT_NEAR(lagged.tau_env.y() - lagged.bias_body.y(), lagged.tau_wind.y(), 1e-6);
}

TEST(WindFeedForward, NegativeTimeConstantIsRefused) {
  EstimatorConfig cfg;
  ASSERT_EQ(vessel::default_vessel_estimator_config(cfg), Status::kOk);
  cfg.wind_feedforward_time_constant_s = -1.0;
  Estimator e;
  EXPECT_EQ(e.init(cfg), Status::kInvalidArgument);
  cfg.wind_feedforward_time_constant_s = std::nan("");
  EXPECT_EQ(e.init(cfg), Status::kInvalidArgument);
}

}  // namespace
}  // namespace dp::estimation
