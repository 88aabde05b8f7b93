// dpfw's watchdog pings (firmware/programs/watchdog_pinger.hpp, issue 15): one per half
// interval while the loop is on time, none in a half-interval with an overrun, none without a
// requested interval; the datagrams counted by what a supervisor socket receives.
#include "firmware/programs/watchdog_pinger.hpp"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstring>
#include <string>

namespace dp::programs {
namespace {

int bound_socket(const std::string& path) {
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_NONBLOCK, 0);
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  std::strncpy(a.sun_path, path.c_str(), sizeof(a.sun_path) - 1U);
  ::unlink(path.c_str());
  EXPECT_EQ(::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof(a)), 0);
  return fd;
}

int received(int fd) {
  int n = 0;
  char buf[64];
  while (::recv(fd, buf, sizeof buf, 0) > 0) ++n;
  return n;
}

TEST(WatchdogPingerTest, PingsEveryHalfIntervalAndWithholdsAfterAnOverrun) {
  const std::string path = testing::TempDir() + "wd_" + std::to_string(::getpid());
  const int fd = bound_socket(path);
  hal::ServiceNotifier n;
  ASSERT_EQ(n.init(path.c_str(), kNsPerS), Status::kOk);
  WatchdogPinger w;
  w.start(kNsPerS, 0, 0U);
  std::uint32_t overruns = 0U;
  // 10 s of 100 ms cycles on time: a ping every 0.5 s (the socket drained as a supervisor would:
  // a datagram socket queues only about 10).
  TimeNs t = 0;
  int got = 0;
  for (; t <= 10 * kNsPerS; t += 100 * kNsPerMs) {
    w.on_cycle(n, t, overruns);
    got += received(fd);
  }
  EXPECT_EQ(w.pings.value(), 20U);
  EXPECT_EQ(got, 20);
  EXPECT_EQ(n.counters().send_failures.value(), 0U);
  // An overrun: the next ping is withheld, the one after is sent.
  ++overruns;
  for (TimeNs end = t + kNsPerS; t < end; t += 100 * kNsPerMs) w.on_cycle(n, t, overruns);
  EXPECT_EQ(w.withheld.value(), 1U);
  EXPECT_EQ(w.pings.value(), 21U);
  // Overruns in every half-interval: no ping at all, the supervisor's watchdog fires.
  for (TimeNs end = t + 3 * kNsPerS; t < end; t += 100 * kNsPerMs) w.on_cycle(n, t, ++overruns);
  EXPECT_EQ(w.pings.value(), 21U);
  EXPECT_EQ(w.withheld.value(), 7U);
  EXPECT_EQ(received(fd), 1);
  ::close(fd);
  ::unlink(path.c_str());
}

TEST(WatchdogPingerTest, NoIntervalNoPings) {
  hal::ServiceNotifier inactive;  // no socket: inactive
  WatchdogPinger w;
  w.start(0, 0, 0U);
  for (TimeNs t = 0; t < 5 * kNsPerS; t += 100 * kNsPerMs) w.on_cycle(inactive, t, 0U);
  EXPECT_EQ(w.pings.value(), 0U);
  EXPECT_EQ(w.withheld.value(), 0U);
}

}  // namespace
}  // namespace dp::programs
