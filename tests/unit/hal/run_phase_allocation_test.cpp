// The firmware rule "nothing is allocated after initialisation", checked with a counting
// operator new (tests/support/alloc_counter.cpp) around the HAL's run-phase calls.
#include <gtest/gtest.h>

#include "hal/can/tx_queue.hpp"
#include "hal/time/manual_clock.hpp"
#include "tests/support/alloc_counter.hpp"

namespace {

TEST(AllocationCounter, SeesAnAllocation) {
  // Guards the guard: if the hook were not linked, every zero below would be meaningless.
  const dp::test::AllocationWindow window;
  auto* p = new int(3);  // NOLINT
  EXPECT_EQ(*p, 3);
  delete p;  // NOLINT
  EXPECT_GE(window.allocations(), 1U);
}

TEST(RunPhase, TxQueueAndClockAllocateNothing) {
  dp::hal::TxQueue<32> q;
  dp::hal::ManualClock clock;
  const dp::test::AllocationWindow window;
  for (int cycle = 0; cycle < 10000; ++cycle) {
    dp::hal::CanFrame f;
    f.id = static_cast<std::uint32_t>(cycle % 0x7FF);
    f.dlc = 8;
    (void)q.push({f, clock.now_ns() + 100});
    if (q.size() > 16U) {
      (void)q.drop_expired(clock.now_ns());
      q.pop();
    }
    ASSERT_EQ(clock.advance(50), dp::Status::kOk);
  }
  EXPECT_EQ(window.allocations(), 0U);
}

}  // namespace
