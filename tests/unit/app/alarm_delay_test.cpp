// AlarmDelay: a condition is an alarm only after it has held without a break for the delay.
#include "firmware/app/alarm_delay.hpp"

#include <gtest/gtest.h>

namespace dp::app {
namespace {

constexpr TimeNs kS = kNsPerS;

TEST(AlarmDelayTest, RisesOnlyAfterTheConditionHeldForTheDelay) {
  AlarmDelay d;
  EXPECT_FALSE(d.update(true, 10 * kS, 3 * kS));
  EXPECT_EQ(d.since_ns(), 10 * kS);
  EXPECT_FALSE(d.update(true, 12 * kS, 3 * kS));
  EXPECT_TRUE(d.update(true, 13 * kS, 3 * kS));
  EXPECT_TRUE(d.update(true, 20 * kS, 3 * kS));
}

TEST(AlarmDelayTest, ABreakRestartsTheDelay) {
  AlarmDelay d;
  EXPECT_FALSE(d.update(true, 0, 3 * kS));
  EXPECT_FALSE(d.update(true, 2 * kS, 3 * kS));
  EXPECT_FALSE(d.update(false, 2 * kS + 1, 3 * kS));  // one clear cycle
  EXPECT_EQ(d.since_ns(), -1);
  EXPECT_FALSE(d.update(true, 3 * kS, 3 * kS));
  EXPECT_FALSE(d.update(true, 5 * kS, 3 * kS));
  EXPECT_TRUE(d.update(true, 6 * kS, 3 * kS));
}

TEST(AlarmDelayTest, ZeroDelayPassesTheConditionThrough) {
  AlarmDelay d;
  EXPECT_TRUE(d.update(true, 5, 0));
  EXPECT_FALSE(d.update(false, 6, 0));
  EXPECT_TRUE(d.update(true, 7, 0));
  d.reset();
  EXPECT_EQ(d.since_ns(), -1);
}

TEST(AlarmDelayTest, TheHoldKeepsARaisedAlarmThroughShortBreaks) {
  AlarmDelay d;
  const TimeNs delay = 3 * kS;
  const TimeNs hold = 10 * kS;
  EXPECT_FALSE(d.update(true, 0, delay, hold));
  EXPECT_FALSE(d.update(false, 1 * kS, delay, hold));  // not raised yet: nothing to hold
  EXPECT_FALSE(d.update(true, 2 * kS, delay, hold));
  EXPECT_TRUE(d.update(true, 5 * kS, delay, hold));
  EXPECT_TRUE(d.update(false, 6 * kS, delay, hold));    // a pass inside the hold
  EXPECT_TRUE(d.update(true, 7 * kS, delay, hold));     // still raised: the hold restarts
  EXPECT_TRUE(d.update(false, 16 * kS, delay, hold));   // 9 s clear
  EXPECT_FALSE(d.update(false, 17 * kS, delay, hold));  // 10 s clear: gone
  EXPECT_FALSE(d.update(true, 18 * kS, delay, hold));   // a new spell needs the delay again
  EXPECT_TRUE(d.update(true, 21 * kS, delay, hold));
}

}  // namespace
}  // namespace dp::app
