// E2E receiver states for corrupted, repeated, reordered, missing and late frames.
#include <gtest/gtest.h>

#include "firmware/protocol/e2e.hpp"

namespace {

using namespace dp::protocol;
using dp::kNsPerMs;
using dp::Status;
using dp::TimeNs;

constexpr std::uint16_t kId = 0x110;

TEST(Crc8, SaeJ1850CheckValue) {
  const std::uint8_t msg[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(crc8_sae_j1850(msg, sizeof(msg)), 0x4B);  // catalogue check value of CRC-8/SAE-J1850
}

class E2eTest : public ::testing::Test {
 protected:
  void SetUp() override {
    E2eReceiverConfig cfg;
    cfg.data_id = kId;
    cfg.max_delta = 2;
    cfg.sync_frames = 2;
    cfg.timeout_ns = 300 * kNsPerMs;
    ASSERT_EQ(rx.init(cfg), Status::kOk);
  }
  Payload next(std::uint8_t value) {
    Payload p{};
    p[2] = value;
    EXPECT_EQ(tx.protect(p, 8), Status::kOk);
    return p;
  }
  E2eSender tx{kId};
  E2eReceiver rx;
  TimeNs t{0};
};

TEST_F(E2eTest, InSequenceFramesBecomeValidAfterSync) {
  EXPECT_FALSE(rx.valid());
  EXPECT_EQ(rx.on_frame(next(1), 8, t += 100 * kNsPerMs), E2eState::kOk);
  EXPECT_FALSE(rx.valid()) << "one frame is not yet a sequence";
  EXPECT_EQ(rx.on_frame(next(2), 8, t += 100 * kNsPerMs), E2eState::kOk);
  EXPECT_TRUE(rx.valid());
  for (int i = 0; i < 40; ++i) {  // across counter wrap-around
    EXPECT_EQ(rx.on_frame(next(3), 8, t += 100 * kNsPerMs), E2eState::kOk);
  }
  EXPECT_TRUE(rx.valid());
  EXPECT_EQ(rx.counters().ok.value(), 42U);
}

TEST_F(E2eTest, CorruptedFramesAreErrorsAndCounted) {
  (void)rx.on_frame(next(1), 8, t += 100 * kNsPerMs);
  (void)rx.on_frame(next(1), 8, t += 100 * kNsPerMs);
  Payload p = next(1);
  p[5] ^= 0x10;  // a flipped bit
  EXPECT_EQ(rx.on_frame(p, 8, t += 100 * kNsPerMs), E2eState::kError);
  EXPECT_EQ(rx.counters().crc_errors.value(), 1U);
  Payload q = next(1);
  EXPECT_EQ(rx.on_frame(q, 7, t), E2eState::kError);  // wrong length
  EXPECT_EQ(rx.counters().length_errors.value(), 1U);
  // A frame protected for another identifier fails the CRC here.
  E2eSender other{0x111};
  Payload r{};
  ASSERT_EQ(other.protect(r, 8), Status::kOk);
  EXPECT_EQ(rx.on_frame(r, 8, t), E2eState::kError);
  EXPECT_EQ(rx.counters().crc_errors.value(), 2U);
}

TEST_F(E2eTest, RepeatedFrameIsNotFresh) {
  (void)rx.on_frame(next(1), 8, t += 100 * kNsPerMs);
  const Payload p = next(2);
  EXPECT_EQ(rx.on_frame(p, 8, t += 100 * kNsPerMs), E2eState::kOk);
  EXPECT_EQ(rx.on_frame(p, 8, t += 100 * kNsPerMs), E2eState::kRepeated);
  EXPECT_EQ(rx.counters().repeated.value(), 1U);
}

TEST_F(E2eTest, SmallGapIsAcceptedButCountedLargeGapOrReorderIsWrongSequence) {
  (void)rx.on_frame(next(1), 8, t += 100 * kNsPerMs);
  (void)rx.on_frame(next(1), 8, t += 100 * kNsPerMs);
  (void)next(1);  // lost on the bus
  EXPECT_EQ(rx.on_frame(next(1), 8, t += 100 * kNsPerMs), E2eState::kOk);
  EXPECT_EQ(rx.counters().lost_frames.value(), 1U);
  EXPECT_TRUE(rx.valid());
  (void)next(1);
  (void)next(1);  // two lost: delta 3 > max_delta 2
  EXPECT_EQ(rx.on_frame(next(1), 8, t += 100 * kNsPerMs), E2eState::kWrongSequence);
  EXPECT_FALSE(rx.valid());
  EXPECT_EQ(rx.on_frame(next(1), 8, t += 100 * kNsPerMs), E2eState::kOk);
  EXPECT_TRUE(rx.valid()) << "valid again after sync_frames in sequence";
  // Reordered: an older frame arrives after a newer one (delta wraps to 15).
  const Payload older = next(1);
  const Payload newer = next(1);
  EXPECT_EQ(rx.on_frame(newer, 8, t += 100 * kNsPerMs), E2eState::kOk);
  EXPECT_EQ(rx.on_frame(older, 8, t += 1 * kNsPerMs), E2eState::kWrongSequence);
  EXPECT_FALSE(rx.valid());
  EXPECT_EQ(rx.counters().wrong_sequence.value(), 2U);
}

TEST_F(E2eTest, SilentSourceTimesOutAndResynchronises) {
  (void)rx.on_frame(next(1), 8, t += 100 * kNsPerMs);
  (void)rx.on_frame(next(1), 8, t += 100 * kNsPerMs);
  ASSERT_TRUE(rx.valid());
  rx.poll(t + 200 * kNsPerMs);
  EXPECT_TRUE(rx.valid());
  rx.poll(t + 301 * kNsPerMs);
  EXPECT_FALSE(rx.valid());
  EXPECT_EQ(rx.state(), E2eState::kTimedOut);
  EXPECT_EQ(rx.counters().timeouts.value(), 1U);
  rx.poll(t + 900 * kNsPerMs);
  EXPECT_EQ(rx.counters().timeouts.value(), 1U) << "one timeout per silence";
  // A late frame (arriving after the timeout) starts a new sequence; valid after sync.
  t += 1000 * kNsPerMs;
  EXPECT_EQ(rx.on_frame(next(1), 8, t), E2eState::kOk);
  EXPECT_FALSE(rx.valid());
  EXPECT_EQ(rx.on_frame(next(1), 8, t += 100 * kNsPerMs), E2eState::kOk);
  EXPECT_TRUE(rx.valid());
}

// A gap of unknown length (the receive queue overflowed): 17 frames lost look like one to the
// 4-bit counter; after resync() the next frame starts a new sequence instead of being accepted in
// sequence, and nothing is counted lost.
TEST_F(E2eTest, AfterAResyncTheNextFrameStartsANewSequence) {
  (void)rx.on_frame(next(1), 8, t += 100 * kNsPerMs);
  (void)rx.on_frame(next(1), 8, t += 100 * kNsPerMs);
  ASSERT_TRUE(rx.valid());
  for (int i = 0; i < 17; ++i) (void)next(1);  // dropped by the full queue
  rx.resync();
  EXPECT_EQ(rx.on_frame(next(1), 8, t += 100 * kNsPerMs), E2eState::kOk);
  EXPECT_FALSE(rx.valid()) << "a new sequence: valid after sync_frames";
  EXPECT_EQ(rx.counters().lost_frames.value(), 0U);
  EXPECT_EQ(rx.counters().resyncs.value(), 1U);
  EXPECT_EQ(rx.on_frame(next(1), 8, t += 100 * kNsPerMs), E2eState::kOk);
  EXPECT_TRUE(rx.valid());
  rx.resync();
  rx.resync();  // twice before a frame: one gap
  EXPECT_EQ(rx.counters().resyncs.value(), 2U);
}

TEST(E2eReceiverConfig, InvalidConfigurationsAreRefused) {
  E2eReceiver rx;
  E2eReceiverConfig cfg;
  cfg.timeout_ns = 0;
  EXPECT_EQ(rx.init(cfg), Status::kInvalidArgument);
  cfg.timeout_ns = kNsPerMs;
  cfg.max_delta = 0;
  EXPECT_EQ(rx.init(cfg), Status::kInvalidArgument);
  cfg.max_delta = 15;
  EXPECT_EQ(rx.init(cfg), Status::kInvalidArgument);
  cfg.max_delta = 1;
  cfg.expected_dlc = 1;
  EXPECT_EQ(rx.init(cfg), Status::kInvalidArgument);
  // Not initialised: every frame is an error, nothing becomes valid.
  Payload p{};
  EXPECT_EQ(rx.on_frame(p, 8, 0), E2eState::kError);
  EXPECT_FALSE(rx.valid());
}

}  // namespace
