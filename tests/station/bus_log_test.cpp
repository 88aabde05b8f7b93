// Reading can-utils bus logs for dp-station's replay: every line the plant node writes reads
// back as the frame it was, and each kind of bad line is refused with its line number.
#include "sim_host/station/bus_log.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include "sim_host/can_node/node_log.hpp"
#include "sim_host/station/replay_bus.hpp"

namespace dp::station {
namespace {

std::string temp_file(const std::string& text) {
  char name[] = "/tmp/dp_bus_log_XXXXXX";
  const int fd = ::mkstemp(name);
  EXPECT_GE(fd, 0);
  std::FILE* f = ::fdopen(fd, "w");
  std::fputs(text.c_str(), f);
  std::fclose(f);
  return name;
}

TEST(BusLogTest, WhatThePlantNodeWritesReadsBack) {
  hal::CanFrame std_frame{};
  std_frame.id = 0x181U;
  std_frame.dlc = 8U;
  for (std::uint8_t i = 0; i < 8U; ++i) {
    std_frame.data[i] = static_cast<std::uint8_t>(0xA0U + i);
  }
  hal::CanFrame ext{};
  ext.id = 0x09F80180U;
  ext.extended = true;
  ext.dlc = 3U;
  ext.data = {0x01, 0xFE, 0x7F};
  hal::CanFrame empty{};
  empty.id = 0x730U;
  for (const auto& [t, f] : {std::pair{TimeNs{12'345'678'000}, std_frame},
                             std::pair{TimeNs{0}, ext}, std::pair{TimeNs{999'999'000}, empty}}) {
    LoggedFrame out;
    std::string why;
    std::string line = sim::candump_line(t, "vcan1", f);
    line.pop_back();  // the newline
    ASSERT_TRUE(parse_bus_log_line(line, out, why)) << line << ": " << why;
    EXPECT_EQ(out.time_ns, t);
    EXPECT_EQ(out.interface_name, "vcan1");
    EXPECT_EQ(out.frame.id, f.id);
    EXPECT_EQ(out.frame.extended, f.extended);
    ASSERT_EQ(out.frame.dlc, f.dlc);
    for (std::size_t i = 0; i < f.dlc; ++i) {
      EXPECT_EQ(out.frame.data[i], f.data[i]);
    }
  }
}

TEST(BusLogTest, BadLinesAreRefusedWithTheirReason) {
  const std::pair<const char*, const char*> cases[] = {
      {"12.5 vcan0 123#00", "expected '(seconds.fraction)"},
      {"(12.5 vcan0 123#00", "no ')'"},
      {"(12) vcan0 123#00", "is not seconds.fraction"},
      {"(1x.5) vcan0 123#00", "is not seconds.fraction"},
      {"(1.5)", "no interface name"},
      {"(1.5) vcan0 12300", "no '#'"},
      {"(1.5) vcan0 1234#00", "neither 3 (11-bit) nor 8 (29-bit)"},
      {"(1.5) vcan0 12G#00", "is not hex"},
      {"(1.5) vcan0 123#0", "is not 0 to 8 bytes"},
      {"(1.5) vcan0 123#000102030405060708", "is not 0 to 8 bytes"},
      {"(1.5) vcan0 123#0Z", "is not hex"},
      {"(1.5) vcan0 FFFFFFFF#00", "does not fit its format"},
      {"(1.5) vcan0 123#R", "remote or CAN FD"},
      {"(1.5) vcan0 123##100", "remote or CAN FD"},
  };
  for (const auto& [line, reason] : cases) {
    LoggedFrame out;
    std::string why;
    EXPECT_FALSE(parse_bus_log_line(line, out, why)) << line;
    EXPECT_NE(why.find(reason), std::string::npos) << line << " -> " << why;
  }
}

TEST(BusLogTest, AFileIsSortedCountedAndABadLineNamed) {
  const std::string good = temp_file(
      "# a comment\n"
      "(2.000000) vcan1 180#0011223344556677\n"
      "\n"
      "(1.000000) vcan1 181#00\n"
      "(1.500000) vcan0 123#R\n"
      "(3.000000) vcan0 09F80180#01\n");
  BusLogCounts c;
  const std::vector<LoggedFrame> frames = read_bus_log(good, c);
  EXPECT_EQ(c.lines, 6U);
  EXPECT_EQ(c.blank, 2U);
  EXPECT_EQ(c.remote_or_fd, 1U);
  EXPECT_EQ(c.out_of_order, 1U);
  ASSERT_EQ(frames.size(), 3U);
  EXPECT_EQ(frames[0].time_ns, 1 * kNsPerS);
  EXPECT_EQ(frames[1].time_ns, 2 * kNsPerS);
  // The control bus is the interface that carries DpStatus.
  std::string chosen;
  const auto control = control_bus_frames(frames, "", chosen);
  EXPECT_EQ(chosen, "vcan1");
  ASSERT_EQ(control.size(), 2U);
  ReplayBus bus(control);
  hal::CanRxFrame rx{};
  EXPECT_EQ(bus.receive(rx), Status::kWouldBlock);
  bus.advance_to(1 * kNsPerS);
  ASSERT_EQ(bus.receive(rx), Status::kOk);
  EXPECT_EQ(rx.frame.id, 0x181U);
  EXPECT_EQ(rx.timestamp_ns, 1 * kNsPerS);
  EXPECT_EQ(bus.receive(rx), Status::kWouldBlock);
  EXPECT_EQ(bus.send(rx.frame, 0), Status::kInvalidArgument);  // a replay cannot send
  EXPECT_EQ(bus.stats().tx_rejected_invalid.value(), 1U);
  EXPECT_THROW((void)control_bus_frames(frames, "can7", chosen), std::runtime_error);

  const std::string bad = temp_file("(1.000000) vcan1 181#00\n(2.0) vcan1 18#00\n");
  try {
    (void)read_bus_log(bad, c);
    FAIL() << "a bad line was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad + ":2: identifier '18'"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW((void)read_bus_log("/nonexistent/bus.log", c), std::runtime_error);
  std::remove(good.c_str());
  std::remove(bad.c_str());
}

}  // namespace
}  // namespace dp::station
