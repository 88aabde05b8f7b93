#include <gtest/gtest.h>

#include "firmware/app/loop_timer.hpp"
#include "hal/time/manual_clock.hpp"

namespace {

using dp::kNsPerMs;
using dp::Status;
using dp::app::LatencyHistogram;
using dp::app::LoopTimer;

TEST(LoopTimer, OnTimeCyclesFollowTheGridWithoutDrift) {
  dp::hal::ManualClock clock{5 * kNsPerMs};
  LoopTimer t;
  ASSERT_EQ(t.init(100 * kNsPerMs, clock.now_ns()), Status::kOk);
  for (int i = 0; i < 1000; ++i) {
    ASSERT_EQ(clock.sleep_until(t.next_wakeup_ns()), Status::kOk);
    ASSERT_EQ(clock.advance(300'000), Status::kOk);  // woke 0.3 ms late
    t.on_wake(clock.now_ns());
    ASSERT_EQ(clock.advance(2 * kNsPerMs), Status::kOk);  // 2 ms of work
    t.on_cycle_end(clock.now_ns());
  }
  EXPECT_EQ(t.next_wakeup_ns(),
            5 * kNsPerMs + 1000 * 100 * kNsPerMs);  // lateness did not accumulate
  EXPECT_EQ(t.overruns().value(), 0U);
  EXPECT_EQ(t.cycles(), 1000U);
  EXPECT_NEAR(t.lateness().percentile_us(0.99), 301.0, 1.0);
  EXPECT_NEAR(t.cycle_time().percentile_us(0.5), 2000.0, 2000.0 * 0.045);
  EXPECT_NEAR(t.interval().percentile_us(0.5), 100000.0, 100000.0 * 0.045);
}

TEST(LoopTimer, OverrunRephasesInsteadOfBursting) {
  dp::hal::ManualClock clock{0};
  LoopTimer t;
  ASSERT_EQ(t.init(100 * kNsPerMs, 0), Status::kOk);
  ASSERT_EQ(clock.sleep_until(t.next_wakeup_ns()), Status::kOk);
  t.on_wake(clock.now_ns());
  ASSERT_EQ(clock.advance(350 * kNsPerMs), Status::kOk);  // one cycle took 3.5 periods
  t.on_cycle_end(clock.now_ns());
  EXPECT_EQ(t.overruns().value(), 1U);
  // The next slot on the original grid after 350 ms is 400 ms; the slots at 100, 200 and
  // 300 ms were missed: 3 slips, and no burst of catch-up cycles.
  EXPECT_EQ(t.next_wakeup_ns(), 400 * kNsPerMs);
  EXPECT_EQ(t.slips().value(), 3U);
  // Back on time afterwards.
  ASSERT_EQ(clock.sleep_until(t.next_wakeup_ns()), Status::kOk);
  t.on_wake(clock.now_ns());
  t.on_cycle_end(clock.now_ns() + kNsPerMs);
  EXPECT_EQ(t.next_wakeup_ns(), 500 * kNsPerMs);
  EXPECT_EQ(t.overruns().value(), 1U);
  EXPECT_EQ(t.init(0, 0), Status::kInvalidArgument);
}

TEST(LatencyHistogram, PercentilesWithinTheStatedResolution) {
  LatencyHistogram h;
  EXPECT_EQ(h.percentile_us(0.5), 0.0);
  for (int i = 1; i <= 1000; ++i) {
    h.add(static_cast<dp::TimeNs>(i) * 10'000);  // 10 us .. 10 ms uniformly
  }
  EXPECT_NEAR(h.percentile_us(0.5), 5000.0, 5000.0 * 0.045);
  EXPECT_NEAR(h.percentile_us(0.99), 9900.0, 9900.0 * 0.045);
  EXPECT_NEAR(h.percentile_us(0.05), 500.0, 1.0);
  EXPECT_DOUBLE_EQ(h.max_us(), 10000.0);
  h.add(-5);
  h.add(100LL * dp::kNsPerS);  // beyond the last bin: counted in the overflow bin
  EXPECT_EQ(h.count(), 1002U);
}

TEST(LatencyHistogram, PercentileNeverExceedsTheMaximum) {
  LatencyHistogram h;
  for (int i = 0; i < 100; ++i) {
    h.add(100'002 * dp::kNsPerUs);  // one value just above a bin's lower edge
  }
  EXPECT_DOUBLE_EQ(h.percentile_us(0.5), 100002.0);
  EXPECT_DOUBLE_EQ(h.percentile_us(0.99), h.max_us());
}

}  // namespace
