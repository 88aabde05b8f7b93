// SocketCAN parts that need no bus: configuration checks and calls before open().
// The bus itself is tested on real vcan in tests/hil/.
#include <gtest/gtest.h>

#include "hal/can/socketcan_bus.hpp"
#include "hal/time/manual_clock.hpp"

namespace {

using dp::Status;
using dp::hal::SocketCanBus;
using dp::hal::SocketCanConfig;

TEST(SocketCanConfig, InterfaceNameMustFitIfnamsiz) {
  SocketCanConfig cfg;
  EXPECT_EQ(cfg.set_interface("vcan0"), Status::kOk);
  EXPECT_STREQ(cfg.interface.data(), "vcan0");
  EXPECT_EQ(cfg.set_interface(""), Status::kInvalidArgument);
  EXPECT_EQ(cfg.set_interface(nullptr), Status::kInvalidArgument);
  EXPECT_EQ(cfg.set_interface("a_name_far_too_long"), Status::kInvalidArgument);
  EXPECT_STREQ(cfg.interface.data(), "vcan0");  // unchanged by the refused calls
}

TEST(SocketCanConfig, FilterTableIsBounded) {
  SocketCanConfig cfg;
  for (std::size_t i = 0; i < SocketCanConfig::kMaxFilters; ++i) {
    ASSERT_EQ(cfg.add_filter({static_cast<std::uint32_t>(i), 0x7FF, false}), Status::kOk);
  }
  EXPECT_EQ(cfg.add_filter({0, 0, false}), Status::kCapacityExceeded);
  EXPECT_EQ(cfg.filter_count, SocketCanConfig::kMaxFilters);
}

TEST(SocketCanBus, RefusesUseBeforeOpenAndCountsInvalidFrames) {
  SocketCanBus bus;
  dp::hal::CanFrame f;
  f.id = 0x123;
  f.dlc = 2;
  EXPECT_EQ(bus.send(f, 100), Status::kNotInitialised);
  dp::hal::CanRxFrame rx;
  EXPECT_EQ(bus.receive(rx), Status::kNotInitialised);
  EXPECT_EQ(bus.flush(0), Status::kNotInitialised);
  f.dlc = 9;
  EXPECT_EQ(bus.send(f, 100), Status::kInvalidArgument);
  EXPECT_EQ(bus.stats().tx_rejected_invalid.value(), 1U);
}

TEST(SocketCanBus, OpenOfMissingInterfaceFailsCleanly) {
  SocketCanBus bus;
  dp::hal::ManualClock clock;
  SocketCanConfig cfg;
  ASSERT_EQ(cfg.set_interface("nocan9"), Status::kOk);
  // Either the kernel has no CAN (socket() fails) or the interface does not exist (bind
  // fails): both are an I/O error with errno kept, and nothing stays open.
  EXPECT_EQ(bus.open(cfg, clock), Status::kIoError);
  EXPECT_NE(bus.last_errno(), 0);
  EXPECT_FALSE(bus.is_open());
  EXPECT_EQ(bus.open(SocketCanConfig{}, clock), Status::kInvalidArgument);
}

}  // namespace
