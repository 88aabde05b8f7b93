// The anemometer plausibility check (firmware/app/wind_check.hpp): spike dropped, persistent
// step accepted, frozen reading unusable, fault held, bad configuration refused.
#include "firmware/app/wind_check.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace dp::app {
namespace {

constexpr TimeNs kS = kNsPerS;

WindSample wind(double speed, double angle) {
  WindSample w{};
  w.speed_m_s = speed;
  w.angle_rad = angle;
  return w;
}

TEST(WindCheck, DropsASpikeAndKeepsTheLastGoodSample) {
  WindCheck c;
  ASSERT_EQ(c.init(WindCheckConfig{}), Status::kOk);
  EXPECT_FALSE(c.usable());  // nothing accepted yet
  c.on_sample(wind(10.0, 1.0), 1 * kS);
  c.on_sample(wind(11.0, 1.1), 2 * kS);
  EXPECT_TRUE(c.usable());
  EXPECT_FALSE(c.fault(2 * kS));
  c.on_sample(wind(40.0, 1.2), 3 * kS);  // +29 m/s in one second
  EXPECT_EQ(c.accepted().speed_m_s, 11.0);
  EXPECT_TRUE(c.usable());
  EXPECT_TRUE(c.fault(3 * kS));
  EXPECT_EQ(c.counters().spikes_rejected.value(), 1U);
  c.on_sample(wind(10.5, 1.2), 4 * kS);
  EXPECT_EQ(c.accepted().speed_m_s, 10.5);
  EXPECT_TRUE(c.fault(13 * kS));   // held fault_hold_ns (10 s) after the hit
  EXPECT_FALSE(c.fault(14 * kS));  // and then clear
}

TEST(WindCheck, AcceptsAStepThatPersists) {
  WindCheckConfig cfg{};
  cfg.max_rejected_in_row = 3;
  WindCheck c;
  ASSERT_EQ(c.init(cfg), Status::kOk);
  c.on_sample(wind(2.0, 0.5), 1 * kS);
  c.on_sample(wind(25.0, 0.5), 2 * kS);
  c.on_sample(wind(25.1, 0.5), 3 * kS);
  EXPECT_EQ(c.accepted().speed_m_s, 2.0);
  c.on_sample(wind(25.2, 0.5), 4 * kS);  // third in a row: the new level is real
  EXPECT_EQ(c.accepted().speed_m_s, 25.2);
  EXPECT_EQ(c.counters().spikes_rejected.value(), 2U);
  EXPECT_EQ(c.counters().reseeds.value(), 1U);
  EXPECT_TRUE(c.fault(4 * kS));
}

TEST(WindCheck, AFrozenReadingIsUnusableUntilItMoves) {
  WindCheckConfig cfg{};
  cfg.freeze_samples = 10;
  WindCheck c;
  ASSERT_EQ(c.init(cfg), Status::kOk);
  for (int k = 1; k <= 9; ++k) c.on_sample(wind(8.0, 2.0), k * kS);
  EXPECT_TRUE(c.usable());  // nine identical samples: still plausible
  EXPECT_FALSE(c.fault(9 * kS));
  c.on_sample(wind(8.0, 2.0), 10 * kS);
  EXPECT_FALSE(c.usable());
  EXPECT_TRUE(c.fault(10 * kS));
  EXPECT_EQ(c.counters().freezes.value(), 1U);
  c.on_sample(wind(8.0, 2.0), 11 * kS);
  EXPECT_EQ(c.counters().freezes.value(), 1U);  // one freeze, one count
  c.on_sample(wind(8.1, 2.0), 12 * kS);
  EXPECT_TRUE(c.usable());
  EXPECT_EQ(c.accepted().speed_m_s, 8.1);
  EXPECT_TRUE(c.fault(21 * kS));  // held 10 s after the last frozen sample (11 s)
  EXPECT_FALSE(c.fault(22 * kS));
}

TEST(WindCheck, RefusesBadConfiguration) {
  WindCheck c;
  WindCheckConfig bad{};
  bad.max_step_m_s = 0.0;
  EXPECT_EQ(c.init(bad), Status::kInvalidArgument);
  bad = WindCheckConfig{};
  bad.max_step_m_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(c.init(bad), Status::kInvalidArgument);
  bad = WindCheckConfig{};
  bad.freeze_samples = 1;
  EXPECT_EQ(c.init(bad), Status::kInvalidArgument);
  bad = WindCheckConfig{};
  bad.max_rejected_in_row = 0;
  EXPECT_EQ(c.init(bad), Status::kInvalidArgument);
  bad = WindCheckConfig{};
  bad.fault_hold_ns = -1;
  EXPECT_EQ(c.init(bad), Status::kInvalidArgument);
}

}  // namespace
}  // namespace dp::app
