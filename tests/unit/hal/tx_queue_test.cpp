#include "hal/can/tx_queue.hpp"

#include <gtest/gtest.h>

namespace {

using dp::Status;
using dp::hal::CanFrame;
using dp::hal::TxItem;
using dp::hal::TxQueue;

CanFrame std_frame(std::uint32_t id, std::uint8_t tag) {
  CanFrame f;
  f.id = id;
  f.dlc = 1;
  f.data[0] = tag;
  return f;
}

CanFrame ext_frame(std::uint32_t id, std::uint8_t tag) {
  CanFrame f = std_frame(id, tag);
  f.extended = true;
  return f;
}

TEST(TxQueue, OrdersByArbitrationThenFifo) {
  TxQueue<8> q;
  ASSERT_EQ(q.push({std_frame(0x300, 1), 100}), Status::kOk);
  ASSERT_EQ(q.push({std_frame(0x100, 2), 100}), Status::kOk);
  ASSERT_EQ(q.push({std_frame(0x300, 3), 100}), Status::kOk);
  ASSERT_EQ(q.push({std_frame(0x200, 4), 100}), Status::kOk);
  const std::uint8_t expected[] = {2, 4, 1, 3};
  for (const std::uint8_t tag : expected) {
    ASSERT_FALSE(q.empty());
    EXPECT_EQ(q.front().frame.data[0], tag);
    q.pop();
  }
  EXPECT_TRUE(q.empty());
}

TEST(TxQueue, StandardFrameWinsOverExtendedWithSameBaseId) {
  TxQueue<4> q;
  // Extended id whose 11 base bits are 0x123.
  ASSERT_EQ(q.push({ext_frame((0x123U << 18U) | 0x5U, 1), 0}), Status::kOk);
  ASSERT_EQ(q.push({std_frame(0x123, 2), 0}), Status::kOk);
  ASSERT_EQ(q.push({ext_frame(0x0U, 3), 0}), Status::kOk);
  EXPECT_EQ(q.front().frame.data[0], 3);  // base id 0 beats everything
  q.pop();
  EXPECT_EQ(q.front().frame.data[0], 2);
  q.pop();
  EXPECT_EQ(q.front().frame.data[0], 1);
}

TEST(TxQueue, RefusesWhenFull) {
  TxQueue<2> q;
  ASSERT_EQ(q.push({std_frame(1, 1), 0}), Status::kOk);
  ASSERT_EQ(q.push({std_frame(2, 2), 0}), Status::kOk);
  EXPECT_EQ(q.push({std_frame(3, 3), 0}), Status::kCapacityExceeded);
  EXPECT_EQ(q.size(), 2U);
}

TEST(TxQueue, DropsOnlyExpiredFrames) {
  TxQueue<4> q;
  ASSERT_EQ(q.push({std_frame(1, 1), 10}), Status::kOk);
  ASSERT_EQ(q.push({std_frame(2, 2), 30}), Status::kOk);
  ASSERT_EQ(q.push({std_frame(3, 3), 20}), Status::kOk);
  EXPECT_EQ(q.drop_expired(20), 2U);  // deadline == now counts as expired
  ASSERT_EQ(q.size(), 1U);
  EXPECT_EQ(q.front().frame.data[0], 2);
}

TEST(CanFrame, ValidityChecksIdWidthAndLength) {
  CanFrame f = std_frame(0x7FF, 0);
  EXPECT_TRUE(f.valid());
  f.id = 0x800;
  EXPECT_FALSE(f.valid());
  f.extended = true;
  EXPECT_TRUE(f.valid());
  f.id = 0x2000'0000U;
  EXPECT_FALSE(f.valid());
  f.id = 1;
  f.dlc = 9;
  EXPECT_FALSE(f.valid());
}

}  // namespace
