// A bus that loses frames (firmware/app/frame_loss_check.hpp, issue 13).
#include "firmware/app/frame_loss_check.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace dp::app {
namespace {

constexpr TimeNs kPeriod = 100 * kNsPerMs;

// A bus of `rate` sequenced frames per cycle that loses `lost_per_cycle` of them, for `cycles`.
struct BusFeed {
  std::uint64_t received{0};
  std::uint64_t lost{0};
  TimeNs now{0};
  int run(FrameLossCheck& c, int cycles, std::uint64_t rate, std::uint64_t lost_per_cycle) {
    int on_cycles = 0;
    for (int i = 0; i < cycles; ++i) {
      received += rate - lost_per_cycle;
      lost += lost_per_cycle;
      on_cycles += c.update(received, lost, now) ? 1 : 0;
      now += kPeriod;
    }
    return on_cycles;
  }
};

TEST(FrameLossCheck, RefusesAConfigurationOutsideItsRanges) {
  FrameLossCheck c;
  FrameLossCheckConfig cfg{};
  EXPECT_EQ(c.init(cfg), Status::kOk);
  for (double r : {0.0, 1.0, -0.1, 2.0}) {
    FrameLossCheckConfig bad = cfg;
    bad.max_loss_ratio = r;
    EXPECT_EQ(c.init(bad), Status::kInvalidArgument) << r;
  }
  FrameLossCheckConfig bad = cfg;
  bad.window_ns = 0;
  EXPECT_EQ(c.init(bad), Status::kInvalidArgument);
  bad = cfg;
  bad.min_frames = 0U;
  EXPECT_EQ(c.init(bad), Status::kInvalidArgument);
  bad = cfg;
  bad.hold_ns = -1;
  EXPECT_EQ(c.init(bad), Status::kInvalidArgument);
}

TEST(FrameLossCheck, RaisesAboveTheLimitWithinASecondAndHoldsAfterIt) {
  FrameLossCheck c;
  FrameLossCheckConfig cfg{};
  ASSERT_EQ(c.init(cfg), Status::kOk);
  BusFeed bus;
  EXPECT_EQ(bus.run(c, 100, 7, 0), 0) << "no loss, no alarm";
  // Judged once 100 frames are in the window: from the 16th cycle (7 x 15 = 105 after the first).
  EXPECT_EQ(c.counters().judged.value(), 100U - 15U);
  // 10 % lost: the window (5-6 s, about 300 clean frames before) passes 3 % after 12-15 lost
  // frames: 12 / (273 + 120) = 3.05 % once its oldest slice has moved on at the 11th.
  int first = -1;
  for (int i = 0; i < 40 && first < 0; ++i) {
    if (bus.run(c, 1, 10, 1) > 0) first = i;
  }
  EXPECT_EQ(first, 11);
  EXPECT_GT(c.last_ratio(), cfg.max_loss_ratio);
  (void)bus.run(c, 100, 10, 1);
  EXPECT_NEAR(c.last_ratio(), 0.10, 0.005) << "a whole window of it";
  EXPECT_NEAR(c.peak_ratio(), 0.10, 0.005);
  // The loss stops: the window falls below 3 % once 16 or fewer of its 50-60 cycles had a loss
  // (3.5-4.5 s later), and the alarm holds 10 s (100 cycles) more.
  const int held = bus.run(c, 200, 10, 0);
  EXPECT_GE(held, 135);
  EXPECT_LE(held, 155);
  EXPECT_FALSE(c.lossy());
}

TEST(FrameLossCheck, ALossBelowTheLimitOrAQuietBusIsNotJudgedAFault) {
  FrameLossCheck c;
  ASSERT_EQ(c.init(FrameLossCheckConfig{}), Status::kOk);
  BusFeed bus;
  // 1 % lost (one frame in 100): below 3 %.
  for (int i = 0; i < 100; ++i) {
    EXPECT_FALSE(bus.run(c, 1, 10, i % 10 == 0 ? 1U : 0U) > 0) << i;
  }
  // A quiet bus (1 frame per cycle, 50 in a window): half of them lost is not judged.
  FrameLossCheck quiet;
  ASSERT_EQ(quiet.init(FrameLossCheckConfig{}), Status::kOk);
  BusFeed slow;
  std::uint64_t lost = 0;
  for (int i = 0; i < 200; ++i) {
    slow.received += static_cast<std::uint64_t>(i % 2);
    lost += static_cast<std::uint64_t>(1 - i % 2);
    EXPECT_FALSE(quiet.update(slow.received, lost, slow.now));
    slow.now += kPeriod;
  }
  EXPECT_EQ(quiet.counters().judged.value(), 0U);
}

}  // namespace
}  // namespace dp::app
