// Skipped steps (issue 13): when a step comes more than one period after the previous one (an
// overrun made dpfw skip cycles), the estimator first predicts across the periods in between, so
// the observer integrates the time that really passed. Compared with an estimator that ran every
// period on the same thrust: the velocity gained across the gap agrees; at most
// kMaxCatchUpPeriods are predicted, a longer gap is counted.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/estimation/estimator.hpp"
#include "firmware/vessel/default_vessel.hpp"

namespace dp::estimation {
namespace {

EstimatorInput input(const EstimatorConfig& cfg, TimeNs now_ns, int k) {
  EstimatorInput in;
  in.now_ns = now_ns;
  const double wiggle = (k % 2 == 0 ? 1.0 : -1.0) * 1e-9;
  for (std::size_t r = 0; r < cfg.position_count; ++r) {
    in.position[r] =
        PositionFix{true, now_ns, cfg.origin_lat_rad + wiggle, cfg.origin_lon_rad - wiggle};
  }
  for (std::size_t r = 0; r < cfg.heading_count; ++r) {
    in.heading[r] = HeadingMeasurement{true, now_ns, wiggle};
  }
  in.thrust = Vector3{2.0e5, 0.0, 0.0};  // surge, N
  return in;
}

TEST(CatchUp, SkippedStepsArePredictedAcross) {
  EstimatorConfig cfg;
  ASSERT_EQ(vessel::default_vessel_estimator_config(cfg), Status::kOk);
  const auto h_ns = static_cast<TimeNs>(std::llround(cfg.observer.period_s * 1e9));
  Estimator every, skipping;
  ASSERT_EQ(every.init(cfg), Status::kOk);
  ASSERT_EQ(skipping.init(cfg), Status::kOk);
  EstimatorOutput a, b;
  int k = 0;
  for (; k < 50; ++k) {
    ASSERT_EQ(every.step(input(cfg, k * h_ns, k), a), Status::kOk);
    ASSERT_EQ(skipping.step(input(cfg, k * h_ns, k), b), Status::kOk);
  }
  ASSERT_TRUE(a.valid);
  const double before = a.nu.x();
  ASSERT_DOUBLE_EQ(b.nu.x(), before);
  // Five periods pass: `every` steps five times, `skipping` once (four skipped).
  for (int j = 0; j < 5; ++j, ++k) {
    ASSERT_EQ(every.step(input(cfg, k * h_ns, k), a), Status::kOk);
  }
  ASSERT_EQ(skipping.step(input(cfg, (k - 1) * h_ns, k - 1), b), Status::kOk);
  const double gained_every = a.nu.x() - before;
  const double gained_skipping = b.nu.x() - before;
  ASSERT_GT(gained_every, 0.0);
  EXPECT_NEAR(gained_skipping, gained_every, 0.1 * gained_every);
  EXPECT_EQ(skipping.counters().catch_up_periods.value(), 4U);
  EXPECT_EQ(every.counters().catch_up_periods.value(), 0U);
  EXPECT_EQ(skipping.counters().catch_up_capped.value(), 0U);

  // A gap of 30 periods: 10 predicted, the cap counted.
  k += 29;
  ASSERT_EQ(skipping.step(input(cfg, k * h_ns, k), b), Status::kOk);
  EXPECT_EQ(skipping.counters().catch_up_periods.value(), 4U + kMaxCatchUpPeriods);
  EXPECT_EQ(skipping.counters().catch_up_capped.value(), 1U);
  EXPECT_TRUE(b.nu.allFinite());
}

TEST(CatchUp, JitterBelowHalfAPeriodIsNoGap) {
  EstimatorConfig cfg;
  ASSERT_EQ(vessel::default_vessel_estimator_config(cfg), Status::kOk);
  const auto h_ns = static_cast<TimeNs>(std::llround(cfg.observer.period_s * 1e9));
  Estimator e;
  ASSERT_EQ(e.init(cfg), Status::kOk);
  EstimatorOutput out;
  for (int k = 0; k < 100; ++k) {
    // A cycle late by up to 0.4 periods (the loop timer never starts one early): intervals of
    // 0.6 to 1.4 periods are no gap.
    const TimeNs jitter = k % 3 == 0 ? 2 * h_ns / 5 : 0;
    ASSERT_EQ(e.step(input(cfg, k * h_ns + jitter, k), out), Status::kOk);
  }
  EXPECT_EQ(e.counters().catch_up_periods.value(), 0U);
}

}  // namespace
}  // namespace dp::estimation
