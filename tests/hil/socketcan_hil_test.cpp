// hal/ SocketCAN backend on a real (virtual) CAN bus. Run only through run_with_vcan.sh, which
// provides vcan0 and vcan1 (on the host, or in a qemu VM with Debian's stock kernel).
//
// vcan0: plain virtual bus (frames, filters, error frames).
// vcan1: the test puts a netem qdisc on it (delay + small limit), which makes the kernel push
//        back on writes (ENOBUFS / EAGAIN) the way a busy real controller does.
#include <linux/can.h>
#include <linux/can/error.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string>

#include "hal/can/socketcan_bus.hpp"
#include "hal/time/monotonic_clock.hpp"
#include "tests/support/alloc_counter.hpp"

namespace {

using dp::Status;
using dp::TimeNs;
using dp::hal::CanBusState;
using dp::hal::CanFrame;
using dp::hal::CanRxFrame;
using dp::hal::SocketCanBus;
using dp::hal::SocketCanConfig;
using dp::hal::SocketCanFilter;

dp::hal::MonotonicClock g_clock;

SocketCanConfig config_for(const char* ifname) {
  SocketCanConfig cfg;
  EXPECT_EQ(cfg.set_interface(ifname), Status::kOk);
  return cfg;
}

CanFrame make_frame(std::uint32_t id, bool extended, std::uint8_t dlc, std::uint8_t seed) {
  CanFrame f;
  f.id = id;
  f.extended = extended;
  f.dlc = dlc;
  for (std::uint8_t i = 0; i < dlc; ++i) {
    f.data[i] = static_cast<std::uint8_t>(seed + i);
  }
  return f;
}

// Waits (bounded) for one data frame.
Status receive_within(SocketCanBus& bus, CanRxFrame& out, TimeNs timeout_ns) {
  const TimeNs end = g_clock.now_ns() + timeout_ns;
  for (;;) {
    const Status st = bus.receive(out);
    if (st != Status::kWouldBlock || g_clock.now_ns() > end) {
      return st;
    }
    (void)g_clock.sleep_until(g_clock.now_ns() + 200 * dp::kNsPerUs);
  }
}

// Drains everything pending within a short quiet period; returns the number of data frames.
int drain(SocketCanBus& bus, TimeNs quiet_ns = 50 * dp::kNsPerMs) {
  int n = 0;
  CanRxFrame rx;
  while (receive_within(bus, rx, quiet_ns) == Status::kOk) {
    ++n;
  }
  return n;
}

// A raw socket outside the HAL, to write what a misbehaving node or the driver would.
class RawSocket {
 public:
  explicit RawSocket(const char* ifname) {
    fd_ = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
    EXPECT_GE(fd_, 0) << std::strerror(errno);
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = static_cast<int>(::if_nametoindex(ifname));
    EXPECT_EQ(::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)), 0)
        << std::strerror(errno);
  }
  ~RawSocket() { ::close(fd_); }
  RawSocket(const RawSocket&) = delete;
  RawSocket& operator=(const RawSocket&) = delete;
  void write_frame(canid_t id, std::uint8_t len, const std::uint8_t* data) const {
    can_frame f{};
    f.can_id = id;
    f.len = len;
    std::memcpy(f.data, data, len);
    ASSERT_EQ(::write(fd_, &f, sizeof(f)), static_cast<ssize_t>(sizeof(f))) << std::strerror(errno);
  }

 private:
  int fd_{-1};
};

TEST(SocketCanHil, StandardAndExtendedFramesCrossBetweenTwoSockets) {
  SocketCanBus tx;
  SocketCanBus rx;
  ASSERT_EQ(tx.open(config_for("vcan0"), g_clock), Status::kOk) << std::strerror(tx.last_errno());
  ASSERT_EQ(rx.open(config_for("vcan0"), g_clock), Status::kOk) << std::strerror(rx.last_errno());

  const CanFrame std_frame = make_frame(0x123, false, 8, 0x10);
  const CanFrame ext_frame = make_frame(0x09F1'1223U, true, 8, 0xA0);  // NMEA 2000 style id
  const CanFrame short_frame = make_frame(0x7FF, false, 0, 0);
  const TimeNs deadline = g_clock.now_ns() + 100 * dp::kNsPerMs;
  ASSERT_EQ(tx.send(std_frame, deadline), Status::kOk);
  ASSERT_EQ(tx.send(ext_frame, deadline), Status::kOk);
  ASSERT_EQ(tx.send(short_frame, deadline), Status::kOk);
  ASSERT_EQ(tx.flush(g_clock.now_ns()), Status::kOk);
  EXPECT_EQ(tx.stats().tx_frames.value(), 3U);

  // Arbitration order from the TX queue: 0x123 (std), the extended frame (its 11 base bits
  // are 0x27C), then 0x7FF (std).
  const CanFrame expected[] = {std_frame, ext_frame, short_frame};
  for (const CanFrame& want : expected) {
    CanRxFrame got;
    ASSERT_EQ(receive_within(rx, got, 500 * dp::kNsPerMs), Status::kOk);
    EXPECT_EQ(got.frame.id, want.id);
    EXPECT_EQ(got.frame.extended, want.extended);
    ASSERT_EQ(got.frame.dlc, want.dlc);
    for (std::uint8_t i = 0; i < want.dlc; ++i) {
      EXPECT_EQ(got.frame.data[i], want.data[i]);
    }
    EXPECT_GT(got.timestamp_ns, 0);
  }
  EXPECT_EQ(rx.stats().rx_frames.value(), 3U);
  // The sender does not hear itself unless asked to.
  EXPECT_EQ(drain(tx), 0);
}

TEST(SocketCanHil, KernelFilterPassesOnlyMatchingFrames) {
  SocketCanBus tx;
  SocketCanBus filtered;
  ASSERT_EQ(tx.open(config_for("vcan0"), g_clock), Status::kOk);
  SocketCanConfig cfg = config_for("vcan0");
  // Extended: PGN 129025 (0x1F801) from any source and priority: id bits 8..25.
  ASSERT_EQ(cfg.add_filter(SocketCanFilter{0x1F801U << 8U, 0x3FFFFU << 8U, true}), Status::kOk);
  // Standard: exactly 0x181.
  ASSERT_EQ(cfg.add_filter(SocketCanFilter{0x181U, 0x7FFU, false}), Status::kOk);
  ASSERT_EQ(filtered.open(cfg, g_clock), Status::kOk);

  const TimeNs deadline = g_clock.now_ns() + 100 * dp::kNsPerMs;
  const CanFrame pass_ext = make_frame((2U << 26U) | (0x1F801U << 8U) | 0x17U, true, 8, 1);
  const CanFrame drop_ext = make_frame((2U << 26U) | (0x1F112U << 8U) | 0x17U, true, 8, 2);
  const CanFrame pass_std = make_frame(0x181, false, 4, 3);
  const CanFrame drop_std = make_frame(0x182, false, 4, 4);
  // Same 11 bits as the std filter but extended format: the format bit must be checked too.
  const CanFrame drop_fmt = make_frame(0x181, true, 4, 5);
  for (const CanFrame& f : {pass_ext, drop_ext, pass_std, drop_std, drop_fmt}) {
    ASSERT_EQ(tx.send(f, deadline), Status::kOk);
  }
  ASSERT_EQ(tx.flush(g_clock.now_ns()), Status::kOk);

  int got_ext = 0;
  int got_std = 0;
  CanRxFrame got;
  while (receive_within(filtered, got, 100 * dp::kNsPerMs) == Status::kOk) {
    if (got.frame.extended && got.frame.id == pass_ext.id) {
      ++got_ext;
    } else if (!got.frame.extended && got.frame.id == pass_std.id) {
      ++got_std;
    } else {
      ADD_FAILURE() << "filter let through id 0x" << std::hex << got.frame.id;
    }
  }
  EXPECT_EQ(got_ext, 1);
  EXPECT_EQ(got_std, 1);
}

TEST(SocketCanHil, ErrorFramesDriveBusStateAndCounters) {
  SocketCanBus bus;
  ASSERT_EQ(bus.open(config_for("vcan0"), g_clock), Status::kOk);
  const RawSocket driver("vcan0");
  std::uint8_t data[8] = {};

  // Controller goes error passive.
  data[1] = CAN_ERR_CRTL_TX_PASSIVE;
  driver.write_frame(CAN_ERR_FLAG | CAN_ERR_CRTL, 8, data);
  // Then bus-off.
  std::memset(data, 0, sizeof(data));
  driver.write_frame(CAN_ERR_FLAG | CAN_ERR_BUSOFF, 8, data);
  // A data frame after the error frames is still delivered.
  const std::uint8_t payload[2] = {0xCA, 0xFE};
  driver.write_frame(0x321, 2, payload);

  CanRxFrame got;
  ASSERT_EQ(receive_within(bus, got, 500 * dp::kNsPerMs), Status::kOk);
  EXPECT_EQ(got.frame.id, 0x321U);
  EXPECT_EQ(bus.state(), CanBusState::kBusOff);
  EXPECT_EQ(bus.stats().error_frames.value(), 2U);
  EXPECT_EQ(bus.stats().controller_problems.value(), 1U);
  EXPECT_EQ(bus.stats().bus_off_events.value(), 1U);

  // While bus-off nothing is written; a queued frame expires at its deadline and is counted.
  const TimeNs now = g_clock.now_ns();
  ASSERT_EQ(bus.send(make_frame(0x10, false, 1, 0), now + 5 * dp::kNsPerMs), Status::kOk);
  EXPECT_EQ(bus.flush(now), Status::kBusOff);
  EXPECT_EQ(bus.tx_queued(), 1U);
  EXPECT_EQ(bus.flush(now + 10 * dp::kNsPerMs), Status::kBusOff);
  EXPECT_EQ(bus.tx_queued(), 0U);
  EXPECT_EQ(bus.stats().tx_expired.value(), 1U);
  EXPECT_EQ(bus.stats().tx_frames.value(), 0U);

  // The controller restarts: back to active, and transmission resumes.
  std::memset(data, 0, sizeof(data));
  driver.write_frame(CAN_ERR_FLAG | CAN_ERR_RESTARTED, 8, data);
  EXPECT_EQ(drain(bus), 0);  // consumes the error frame; no data frame
  EXPECT_EQ(bus.state(), CanBusState::kActive);
  EXPECT_EQ(bus.stats().restarts.value(), 1U);
  ASSERT_EQ(bus.send(make_frame(0x11, false, 1, 0), g_clock.now_ns() + 100 * dp::kNsPerMs),
            Status::kOk);
  EXPECT_EQ(bus.flush(g_clock.now_ns()), Status::kOk);
  EXPECT_EQ(bus.stats().tx_frames.value(), 1U);
  // Counters never decrease.
  EXPECT_EQ(bus.stats().bus_off_events.value(), 1U);
  EXPECT_EQ(bus.stats().error_frames.value(), 3U);
}

TEST(SocketCanHil, BackPressureKeepsFramesUntilDeadlineAndLosesNoneSilently) {
  // netem holds each frame 300 ms and queues at most 4: the 5th write in a burst is refused
  // by the kernel (ENOBUFS), as a busy controller's queue would refuse it.
  const int rc = std::system("tc qdisc replace dev vcan1 root netem delay 300ms limit 4");
  ASSERT_EQ(rc, 0) << "could not install the netem qdisc on vcan1 (tc and sch_netem needed)";

  SocketCanBus tx;
  SocketCanBus rx;
  ASSERT_EQ(tx.open(config_for("vcan1"), g_clock), Status::kOk);
  ASSERT_EQ(rx.open(config_for("vcan1"), g_clock), Status::kOk);

  constexpr int kFrames = 20;
  const TimeNs t0 = g_clock.now_ns();
  const TimeNs deadline = t0 + 10 * dp::kNsPerS;  // long: every frame must get through
  for (int i = 0; i < kFrames; ++i) {
    ASSERT_EQ(tx.send(make_frame(0x200U + static_cast<std::uint32_t>(i), false, 8,
                                 static_cast<std::uint8_t>(i)),
                      deadline),
              Status::kOk);
  }
  // The run phase of the backend allocates nothing, even while the kernel pushes back.
  const dp::test::AllocationWindow window;
  const Status first = tx.flush(g_clock.now_ns());
  EXPECT_EQ(first, Status::kWouldBlock);
  EXPECT_TRUE(tx.last_errno() == ENOBUFS || tx.last_errno() == EAGAIN)
      << "errno " << tx.last_errno() << " " << std::strerror(tx.last_errno());
  EXPECT_GT(tx.stats().tx_deferred.value(), 0U);
  EXPECT_GT(tx.tx_queued(), 0U);
  EXPECT_LT(tx.tx_queued(), static_cast<std::size_t>(kFrames));

  // Keep flushing as a 10 Hz loop would, until the queue drains.
  while (tx.tx_queued() > 0U && g_clock.now_ns() < deadline) {
    (void)g_clock.sleep_until(g_clock.now_ns() + 20 * dp::kNsPerMs);
    const Status st = tx.flush(g_clock.now_ns());
    EXPECT_TRUE(st == Status::kOk || st == Status::kWouldBlock) << dp::to_string(st);
  }
  EXPECT_EQ(window.allocations(), 0U);
  EXPECT_EQ(tx.tx_queued(), 0U);
  EXPECT_EQ(tx.stats().tx_frames.value(), static_cast<std::uint32_t>(kFrames));
  EXPECT_EQ(tx.stats().tx_expired.value(), 0U);
  // Every frame arrives, in order of identifier (= order sent here).
  int received = 0;
  CanRxFrame got;
  while (receive_within(rx, got, 600 * dp::kNsPerMs) == Status::kOk) {
    EXPECT_EQ(got.frame.id, 0x200U + static_cast<std::uint32_t>(received));
    ++received;
  }
  EXPECT_EQ(received, kFrames);

  // Now with a short deadline: what cannot be written in time is dropped and counted, never
  // sent late; written + expired = sent.
  const TimeNs t1 = g_clock.now_ns();
  for (int i = 0; i < kFrames; ++i) {
    ASSERT_EQ(tx.send(make_frame(0x300U + static_cast<std::uint32_t>(i), false, 8, 0),
                      t1 + 100 * dp::kNsPerMs),
              Status::kOk);
  }
  (void)tx.flush(g_clock.now_ns());
  (void)g_clock.sleep_until(t1 + 150 * dp::kNsPerMs);
  (void)tx.flush(g_clock.now_ns());
  EXPECT_EQ(tx.tx_queued(), 0U);
  EXPECT_GT(tx.stats().tx_expired.value(), 0U);
  EXPECT_EQ(tx.stats().tx_frames.value() + tx.stats().tx_expired.value(),
            static_cast<std::uint32_t>(2 * kFrames));
  const int late = drain(rx, 600 * dp::kNsPerMs);
  EXPECT_EQ(static_cast<std::uint32_t>(late + kFrames), tx.stats().tx_frames.value());
  ASSERT_EQ(std::system("tc qdisc del dev vcan1 root"), 0);
}

TEST(SocketCanHil, TxQueueOverflowIsRejectedAndCounted) {
  SocketCanBus tx;
  ASSERT_EQ(tx.open(config_for("vcan0"), g_clock), Status::kOk);
  const TimeNs deadline = g_clock.now_ns() + dp::kNsPerS;
  for (std::size_t i = 0; i < SocketCanBus::kTxCapacity; ++i) {
    ASSERT_EQ(tx.send(make_frame(0x400, false, 1, 0), deadline), Status::kOk);
  }
  EXPECT_EQ(tx.send(make_frame(0x400, false, 1, 0), deadline), Status::kCapacityExceeded);
  EXPECT_EQ(tx.stats().tx_queue_full.value(), 1U);
  ASSERT_EQ(tx.flush(g_clock.now_ns()), Status::kOk);
  EXPECT_EQ(tx.stats().tx_frames.value(), SocketCanBus::kTxCapacity);
}

}  // namespace
