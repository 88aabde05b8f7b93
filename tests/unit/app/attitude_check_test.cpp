// The MRU plausibility check (firmware/app/attitude_check.hpp): a roll spike dropped and the
// last good sample kept, real motion at sea passed, a persistent step accepted after three
// samples, a sample after an outage accepted, bad configuration refused.
#include "firmware/app/attitude_check.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace dp::app {
namespace {

constexpr TimeNs kTick = 100 * kNsPerMs;  // 10 Hz
constexpr double kDeg = std::numbers::pi / 180.0;

AttitudeSample att(double roll_deg, double pitch_deg) {
  AttitudeSample a{};
  a.roll_rad = roll_deg * kDeg;
  a.pitch_rad = pitch_deg * kDeg;
  return a;
}

TEST(AttitudeCheck, PassesHeavyRollAndDropsASpike) {
  AttitudeCheck c;
  ASSERT_EQ(c.init(AttitudeCheckConfig{}), Status::kOk);
  // 15 deg roll at an 8 s period (12 deg/s peak), 5 deg pitch at 6 s: nothing rejected.
  for (int i = 0; i < 600; ++i) {
    const double t = 0.1 * i;
    c.on_sample(att(15.0 * std::sin(2.0 * std::numbers::pi * t / 8.0),
                    5.0 * std::sin(2.0 * std::numbers::pi * t / 6.0)),
                i * kTick);
  }
  EXPECT_EQ(c.counters().spikes_rejected.value(), 0U);
  EXPECT_FALSE(c.fault(600 * kTick));
  const double before = c.accepted().roll_rad;
  c.on_sample(att(before / kDeg + 20.0, 0.0), 600 * kTick);  // a 20 deg spike
  EXPECT_EQ(c.counters().spikes_rejected.value(), 1U);
  EXPECT_EQ(c.accepted().roll_rad, before);  // the last good one kept
  EXPECT_TRUE(c.fault(600 * kTick));
  EXPECT_TRUE(c.fault(600 * kTick + 10 * kNsPerS));  // held
  EXPECT_FALSE(c.fault(600 * kTick + 11 * kNsPerS));
}

TEST(AttitudeCheck, AcceptsAPersistentStepAndASampleAfterAnOutage) {
  AttitudeCheck c;
  ASSERT_EQ(c.init(AttitudeCheckConfig{}), Status::kOk);
  c.on_sample(att(1.0, 0.0), 0);
  c.on_sample(att(11.0, 0.0), kTick);
  c.on_sample(att(11.0, 0.0), 2 * kTick);
  EXPECT_NEAR(c.accepted().roll_rad, 1.0 * kDeg, 1e-12);
  c.on_sample(att(11.0, 0.0), 3 * kTick);  // third in a row: the new level
  EXPECT_NEAR(c.accepted().roll_rad, 11.0 * kDeg, 1e-12);
  EXPECT_EQ(c.counters().reseeds.value(), 1U);
  // After 60 s without samples any level the hull can reach is plausible.
  c.on_sample(att(-10.0, 3.0), 3 * kTick + 60 * kNsPerS);
  EXPECT_NEAR(c.accepted().roll_rad, -10.0 * kDeg, 1e-12);
}

TEST(AttitudeCheck, RefusesBadConfiguration) {
  AttitudeCheck c;
  AttitudeCheckConfig cfg{};
  cfg.max_rate_rad_s = 0.0;
  EXPECT_EQ(c.init(cfg), Status::kInvalidArgument);
  cfg = AttitudeCheckConfig{};
  cfg.margin_rad = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(c.init(cfg), Status::kInvalidArgument);
  cfg = AttitudeCheckConfig{};
  cfg.max_rejected_in_row = 0U;
  EXPECT_EQ(c.init(cfg), Status::kInvalidArgument);
  EXPECT_EQ(c.init(AttitudeCheckConfig{}), Status::kOk);
}

}  // namespace
}  // namespace dp::app
