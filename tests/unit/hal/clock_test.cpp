#include <gtest/gtest.h>

#include "hal/time/manual_clock.hpp"
#include "hal/time/monotonic_clock.hpp"
#include "hal/time/scaled_clock.hpp"

namespace {

using dp::Status;

TEST(ManualClock, SleepJumpsToDeadlineAndNeverGoesBack) {
  dp::hal::ManualClock clock{1000};
  EXPECT_EQ(clock.now_ns(), 1000);
  ASSERT_EQ(clock.sleep_until(5000), Status::kOk);
  EXPECT_EQ(clock.now_ns(), 5000);
  ASSERT_EQ(clock.sleep_until(10), Status::kOk);  // past deadline: returns at once
  EXPECT_EQ(clock.now_ns(), 5000);
  EXPECT_EQ(clock.advance(-1), Status::kInvalidArgument);
  ASSERT_EQ(clock.advance(7), Status::kOk);
  EXPECT_EQ(clock.now_ns(), 5007);
}

TEST(MonotonicClock, SleepsUntilAbsoluteDeadline) {
  dp::hal::MonotonicClock clock;
  const dp::TimeNs t0 = clock.now_ns();
  EXPECT_GT(t0, 0);
  const dp::TimeNs deadline = t0 + 2 * dp::kNsPerMs;
  ASSERT_EQ(clock.sleep_until(deadline), Status::kOk);
  // Behaviour, not speed: it must not return before the deadline.
  EXPECT_GE(clock.now_ns(), deadline);
  EXPECT_EQ(clock.sleep_until(-1), Status::kInvalidArgument);
}

TEST(ScaledClock, RunsFasterAndNeverWakesBeforeTheScaledDeadline) {
  dp::hal::ScaledClock clock{50.0};
  ASSERT_TRUE(clock.valid());
  // The wall start is read before the scaled one: wall time passing between the two reads
  // (43 us once under qemu-arm) must not count against the sleep.
  dp::hal::MonotonicClock wall;
  const dp::TimeNs w0 = wall.now_ns();
  const dp::TimeNs t0 = clock.now_ns();
  EXPECT_GE(t0, 0);
  // 100 ms of scaled time is 2 ms of wall time at factor 50.
  const dp::TimeNs deadline = t0 + 100 * dp::kNsPerMs;
  ASSERT_EQ(clock.sleep_until(deadline), Status::kOk);
  EXPECT_GE(clock.now_ns(), deadline);
  // Behaviour, not speed: the wall time slept is at least deadline/factor.
  EXPECT_GE(wall.now_ns() - w0, (deadline - t0) / 50 - 1000);
  EXPECT_EQ(clock.sleep_until(-1), Status::kInvalidArgument);
}

TEST(ScaledClock, RefusesFactorsOutsideItsRange) {
  EXPECT_FALSE(dp::hal::ScaledClock{0.0}.valid());
  EXPECT_FALSE(dp::hal::ScaledClock{-2.0}.valid());
  EXPECT_FALSE(dp::hal::ScaledClock{1e6}.valid());
  dp::hal::ScaledClock bad{0.0};
  EXPECT_EQ(bad.sleep_until(10), Status::kInvalidArgument);
}

}  // namespace
