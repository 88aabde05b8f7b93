// Lost frames of one NMEA 2000 stream from its SID (firmware/protocol/sid_sequence.hpp, issue 13).
#include "firmware/protocol/sid_sequence.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace dp::protocol {
namespace {

struct Totals {
  std::uint32_t lost{0};
  std::uint32_t counted{0};
  std::uint32_t reordered{0};
  std::uint32_t resyncs{0};
};

void feed(SidSequence& q, std::uint32_t sid, Totals& t) {
  const SidSequence::Step s = q.on_frame(sid);
  t.lost += s.lost;
  t.counted += s.counted ? 1U : 0U;
  t.reordered += s.reordered ? 1U : 0U;
  t.resyncs += s.resync ? 1U : 0U;
}

TEST(SidSequence, AnUnbrokenSequenceAcrossTheWrapLosesNothing) {
  SidSequence q;
  Totals t;
  for (std::uint32_t i = 0; i < 600; ++i) {
    feed(q, (200U + i) % kSidModulo, t);
  }
  EXPECT_EQ(t.lost, 0U);
  EXPECT_EQ(t.resyncs, 0U);
  // The first frame starts the sequence; losses count after kTrustSteps steps in sequence.
  EXPECT_EQ(t.counted, 600U - 1U - SidSequence::kTrustSteps);
}

TEST(SidSequence, GapsAreCountedOnceTheyLeaveTheReorderWindow) {
  SidSequence q;
  Totals t;
  for (std::uint32_t s = 0; s <= 10; ++s) feed(q, s, t);
  feed(q, 13, t);  // 11 and 12 missing
  EXPECT_EQ(t.lost, 0U) << "not yet: they may still come";
  for (std::uint32_t s = 14; s < 14 + SidSequence::kReorderDepth; ++s) feed(q, s, t);
  EXPECT_EQ(t.lost, 2U);
  for (std::uint32_t s = 14 + SidSequence::kReorderDepth; s < 60; ++s) feed(q, s, t);
  EXPECT_EQ(t.lost, 2U) << "counted once";
}

TEST(SidSequence, ALateFrameFillsItsGapAndIsNoLoss) {
  SidSequence q;
  Totals t;
  for (std::uint32_t s = 0; s <= 10; ++s) feed(q, s, t);
  // 12 overtakes 11 (a delay with jitter), then 15, 13, 14, 16: all came.
  for (std::uint32_t s : {12U, 11U, 15U, 13U, 14U, 16U}) feed(q, s, t);
  for (std::uint32_t s = 17; s < 40; ++s) feed(q, s, t);
  EXPECT_EQ(t.lost, 0U);
  EXPECT_EQ(t.reordered, 3U);
  EXPECT_EQ(t.resyncs, 0U);
  // A copy of a frame already seen is neither received twice nor a loss.
  const SidSequence::Step dup = q.on_frame(39);
  EXPECT_TRUE(dup.duplicate);
  EXPECT_FALSE(dup.counted);
}

TEST(SidSequence, AnOutageOrAJumpResynchronisesWithoutCountingLosses) {
  SidSequence q;
  Totals t;
  for (std::uint32_t s = 0; s <= 20; ++s) feed(q, s, t);
  feed(q, 20 + SidSequence::kMaxStep + 1U, t);  // kMaxStep frames missing: the sensor's outage
  EXPECT_EQ(t.resyncs, 1U);
  for (std::uint32_t s = 26; s < 60; ++s) feed(q, s, t);
  EXPECT_EQ(t.lost, 0U);
  feed(q, 100, t);  // a device restart
  EXPECT_EQ(t.resyncs, 2U);
  EXPECT_EQ(t.lost, 0U);
  // The largest step that counts: kMaxStep - 1 frames lost.
  for (std::uint32_t s = 101; s < 110; ++s) feed(q, s, t);
  feed(q, 109 + SidSequence::kMaxStep, t);
  for (std::uint32_t s = 110 + SidSequence::kMaxStep; s < 140; ++s) feed(q, s, t);
  EXPECT_EQ(t.lost, SidSequence::kMaxStep - 1U);
}

TEST(SidSequence, ADeviceThatDoesNotCountItsSidNeverCountsLosses) {
  SidSequence constant;
  SidSequence random;
  Totals t;
  std::uint32_t x = 12345U;
  for (int i = 0; i < 500; ++i) {
    feed(constant, 7U, t);
    x = x * 1103515245U + 12345U;
    feed(random, (x >> 16) % kSidModulo, t);
    feed(random, 255U, t);  // "not available": ignored
  }
  EXPECT_EQ(t.lost, 0U);
  EXPECT_LT(t.counted, 5U) << "never a trusted sequence, or hardly";
}

TEST(SidSequence, EveryFourthFrameLostIsAQuarterOfTheStream) {
  SidSequence q;
  Totals t;
  for (std::uint32_t i = 0; i < 1000; ++i) {
    if (i < 20 || i % 4 != 3) feed(q, i % kSidModulo, t);
  }
  // 245 frames of 980 after the start lost, but the last window's gaps are still pending.
  EXPECT_NEAR(static_cast<double>(t.lost) / (t.lost + t.counted), 0.25, 0.01);
}

}  // namespace
}  // namespace dp::protocol
