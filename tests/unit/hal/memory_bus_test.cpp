#include <gtest/gtest.h>

#include "hal/can/memory_bus.hpp"
#include "hal/rt/realtime_setup.hpp"
#include "tests/support/alloc_counter.hpp"

namespace {

using dp::Status;
using dp::hal::CanBusState;
using dp::hal::CanFrame;
using dp::hal::CanRxFrame;

using Segment = dp::hal::MemoryBusSegment<3, 4>;

CanFrame frame(std::uint32_t id) {
  CanFrame f;
  f.id = id;
  f.dlc = 1;
  f.data[0] = static_cast<std::uint8_t>(id);
  return f;
}

TEST(MemoryBus, OthersReceiveSenderDoesNot) {
  Segment seg;
  Segment::Node a, b, c;
  ASSERT_EQ(seg.attach(a), Status::kOk);
  ASSERT_EQ(seg.attach(b), Status::kOk);
  ASSERT_EQ(seg.attach(c), Status::kOk);
  Segment::Node d;
  EXPECT_EQ(seg.attach(d), Status::kCapacityExceeded);
  ASSERT_EQ(a.send(frame(0x20), 100), Status::kOk);
  ASSERT_EQ(a.send(frame(0x10), 100), Status::kOk);
  seg.deliver(50);
  CanRxFrame rx;
  for (auto* n : {&b, &c}) {
    ASSERT_EQ(n->receive(rx), Status::kOk);
    EXPECT_EQ(rx.frame.id, 0x10U);  // arbitration order
    EXPECT_EQ(rx.timestamp_ns, 50);
    ASSERT_EQ(n->receive(rx), Status::kOk);
    EXPECT_EQ(rx.frame.id, 0x20U);
    EXPECT_EQ(n->receive(rx), Status::kWouldBlock);
  }
  EXPECT_EQ(a.receive(rx), Status::kWouldBlock);
  EXPECT_EQ(a.stats().tx_frames.value(), 2U);
}

TEST(MemoryBus, ExpiredFramesAndFullQueuesAreCounted) {
  Segment seg;
  Segment::Node a, b;
  ASSERT_EQ(seg.attach(a), Status::kOk);
  ASSERT_EQ(seg.attach(b), Status::kOk);
  ASSERT_EQ(a.send(frame(1), 10), Status::kOk);
  seg.deliver(20);  // past its deadline
  EXPECT_EQ(a.stats().tx_expired.value(), 1U);
  for (std::uint32_t i = 0; i < 6; ++i) {
    ASSERT_EQ(a.send(frame(i), 100), Status::kOk);
  }
  seg.deliver(30);
  EXPECT_EQ(b.stats().rx_kernel_drops.value(), 2U);  // capacity 4
  const dp::test::AllocationWindow window;
  CanRxFrame rx;
  int n = 0;
  while (b.receive(rx) == Status::kOk) {
    EXPECT_FALSE(rx.after_overflow) << "the drops came after these four";
    ++n;
  }
  EXPECT_EQ(n, 4);
  EXPECT_EQ(window.allocations(), 0U);
  // The next frame queued after the drops says so (as the kernel's SO_RXQ_OVFL), once.
  ASSERT_EQ(a.send(frame(7), 100), Status::kOk);
  ASSERT_EQ(a.send(frame(8), 100), Status::kOk);
  seg.deliver(40);
  ASSERT_EQ(b.receive(rx), Status::kOk);
  EXPECT_TRUE(rx.after_overflow);
  ASSERT_EQ(b.receive(rx), Status::kOk);
  EXPECT_FALSE(rx.after_overflow);
}

TEST(MemoryBus, DownNodeLosesFramesAndCountsThem) {
  Segment seg;
  Segment::Node a, b;
  ASSERT_EQ(seg.attach(a), Status::kOk);
  ASSERT_EQ(seg.attach(b), Status::kOk);
  a.set_state(CanBusState::kDown);
  ASSERT_EQ(a.send(frame(1), 100), Status::kOk);
  seg.deliver(0);
  EXPECT_EQ(a.stats().tx_io_errors.value(), 1U);
  CanRxFrame rx;
  EXPECT_EQ(b.receive(rx), Status::kWouldBlock);
}

TEST(RealtimeSetup, RefusesBadPriorityAndReportsWhatItGot) {
  dp::hal::RealtimeReport report;
  EXPECT_EQ(dp::hal::apply_realtime({false, true, 0}, report), Status::kInvalidArgument);
  EXPECT_EQ(dp::hal::apply_realtime({false, true, 100}, report), Status::kInvalidArgument);
  // Nothing requested: nothing to degrade.
  EXPECT_EQ(dp::hal::apply_realtime({false, false, 50}, report), Status::kOk);
  EXPECT_FALSE(report.memory_locked);
  EXPECT_FALSE(report.fifo_active);
}

}  // namespace
