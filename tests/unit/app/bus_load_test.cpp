// Bus load per identifier and the babbler check (firmware/app/bus_load.hpp, issue 13).
#include "firmware/app/bus_load.hpp"

#include <gtest/gtest.h>

namespace dp::app {
namespace {

TEST(BusTalkerCount, RanksTheLoudestIdentifierAndStartsAnewEachWindow) {
  BusTalkerCount c;
  for (int i = 0; i < 10; ++i) {
    c.count(0x120U + static_cast<std::uint32_t>(i % 7), false);  // seven feedbacks
  }
  for (int i = 0; i < 2000; ++i) {
    c.count(0x001U, false);
  }
  c.count(0x0DF11A01U, true);  // a 29-bit identifier is its own, not 0x001's
  const BusLoadReport r = c.take(kNsPerS);
  EXPECT_TRUE(r.valid);
  EXPECT_EQ(r.frames, 2011U);
  EXPECT_EQ(r.top_id, 0x001U);
  EXPECT_FALSE(r.top_extended);
  EXPECT_EQ(r.top_frames, 2000U);
  EXPECT_DOUBLE_EQ(r.top_rate_hz(), 2000.0);
  EXPECT_EQ(r.sequence, 1U);
  const BusLoadReport empty = c.take(kNsPerS);
  EXPECT_EQ(empty.frames, 0U);
  EXPECT_EQ(empty.top_frames, 0U);
  EXPECT_EQ(empty.sequence, 2U);
}

TEST(BusTalkerCount, AFloodOfRandomIdentifiersIsCountedNotLost) {
  BusTalkerCount c;
  std::uint32_t x = 12345U;
  for (int i = 0; i < 20000; ++i) {
    x = x * 1664525U + 1013904223U;
    c.count(x & 0x1FFF'FFFFU, true);
  }
  const BusLoadReport r = c.take(kNsPerS);
  EXPECT_EQ(r.frames, 20000U);
  EXPECT_GT(r.untracked, 0U) << "the table is full: the rest counted as untracked";
  EXPECT_LE(r.top_frames, 3U);  // no single talker: not a babbler by the per-identifier rule
}

TEST(BabblerCheck, RisesOnAFloodedWindowHoldsThenClears) {
  BabblerCheck b;
  BabblerCheckConfig cfg{};
  ASSERT_EQ(b.init(cfg), Status::kOk);
  BusTalkerCount c;
  TimeNs now = 0;
  auto window = [&](int frames_of_one_id) {
    for (int i = 0; i < frames_of_one_id; ++i) {
      c.count(0x001U, false);
    }
    return c.take(kNsPerS);
  };
  BusLoadReport r = window(10);  // 10 Hz: a frame of the DBC
  EXPECT_FALSE(b.update(r, now, now));
  r = window(2000);
  now += kNsPerS;
  EXPECT_TRUE(b.update(r, now, now));
  EXPECT_EQ(b.last_id(), 0x001U);
  EXPECT_DOUBLE_EQ(b.last_rate_hz(), 2000.0);
  r = window(10);  // the flood stopped: held for the hold time
  now += kNsPerS;
  EXPECT_TRUE(b.update(r, now, now));
  now += cfg.hold_ns;
  EXPECT_FALSE(b.update(r, now, now)) << "cleared after the hold";
  EXPECT_EQ(b.counters().flooded.value(), 1U);
  // A monitor that stopped: its last report is not judged again.
  r = window(5000);
  EXPECT_FALSE(b.update(r, now - 4 * kNsPerS, now));
  EXPECT_EQ(b.counters().stale.value(), 1U);
  BabblerCheckConfig bad{};
  bad.max_frames_per_s = 0.0;
  EXPECT_EQ(b.init(bad), Status::kInvalidArgument);
}

}  // namespace
}  // namespace dp::app
