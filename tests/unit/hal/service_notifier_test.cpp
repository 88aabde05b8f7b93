// systemd's notify protocol (hal/supervision/service_notifier.hpp, issue 15): the datagrams reach
// a socket bound where $NOTIFY_SOCKET says (a path or the abstract namespace), the watchdog
// interval is read as sd_watchdog_enabled(3) reads it, and without $NOTIFY_SOCKET nothing is sent.
#include "hal/supervision/service_notifier.hpp"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <string>

namespace dp::hal {
namespace {

// The supervisor's end: a datagram socket bound to `name` ("/path" or "@abstract").
class Listener {
 public:
  explicit Listener(const std::string& name) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_NONBLOCK, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::memcpy(a.sun_path, name.data(), name.size());
    if (name[0] == '@') a.sun_path[0] = '\0';
    if (name[0] == '/') ::unlink(name.c_str());
    const auto len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + name.size());
    ok_ = ::bind(fd_, reinterpret_cast<const sockaddr*>(&a), len) == 0;
    if (name[0] == '/') path_ = name;
  }
  Listener(const Listener&) = delete;
  Listener& operator=(const Listener&) = delete;
  ~Listener() {
    ::close(fd_);
    if (!path_.empty()) ::unlink(path_.c_str());
  }
  [[nodiscard]] bool ok() const { return ok_; }
  /// The next datagram, "" if none is queued.
  std::string next() {
    char buf[512];
    const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
    return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
  }

 private:
  int fd_{-1};
  bool ok_{false};
  std::string path_;
};

std::string temp_socket(const char* tag) {
  return testing::TempDir() + "notify_" + tag + "_" + std::to_string(::getpid());
}

TEST(ServiceNotifierTest, ReadyWatchdogStoppingReachAPathSocket) {
  const std::string path = temp_socket("path");
  Listener l(path);
  ASSERT_TRUE(l.ok());
  ServiceNotifier n;
  ASSERT_EQ(n.init(path.c_str(), 2 * kNsPerS), Status::kOk);
  EXPECT_TRUE(n.active());
  EXPECT_EQ(n.watchdog_interval_ns(), 2 * kNsPerS);
  EXPECT_EQ(n.ready(), Status::kOk);
  EXPECT_EQ(n.watchdog(), Status::kOk);
  EXPECT_EQ(n.send("STATUS=holding station"), Status::kOk);
  EXPECT_EQ(n.stopping(), Status::kOk);
  EXPECT_EQ(l.next(), "READY=1");
  EXPECT_EQ(l.next(), "WATCHDOG=1");
  EXPECT_EQ(l.next(), "STATUS=holding station");
  EXPECT_EQ(l.next(), "STOPPING=1");
  EXPECT_EQ(l.next(), "");
  EXPECT_EQ(n.counters().sent.value(), 4U);
  EXPECT_EQ(n.counters().send_failures.value(), 0U);
}

TEST(ServiceNotifierTest, AbstractNamespaceSocket) {
  const std::string name = "@dp_notify_test_" + std::to_string(::getpid());
  Listener l(name);
  ASSERT_TRUE(l.ok());
  ServiceNotifier n;
  ASSERT_EQ(n.init(name.c_str(), 0), Status::kOk);
  EXPECT_EQ(n.watchdog_interval_ns(), 0);
  EXPECT_EQ(n.ready(), Status::kOk);
  EXPECT_EQ(l.next(), "READY=1");
}

// The supervisor gone: the send fails at once (never blocks), and is counted.
TEST(ServiceNotifierTest, AMissingSocketIsCountedNotWaitedFor) {
  ServiceNotifier n;
  ASSERT_EQ(n.init((temp_socket("nobody") + "_absent").c_str(), kNsPerS), Status::kOk);
  EXPECT_EQ(n.watchdog(), Status::kIoError);
  EXPECT_EQ(n.watchdog(), Status::kIoError);
  EXPECT_EQ(n.counters().send_failures.value(), 2U);
  EXPECT_EQ(n.counters().sent.value(), 0U);
}

TEST(ServiceNotifierTest, BadNamesAreRefused) {
  ServiceNotifier n;
  EXPECT_EQ(n.init("relative/path", 0), Status::kInvalidArgument);
  EXPECT_EQ(n.init("@", 0), Status::kInvalidArgument);
  EXPECT_EQ(n.init(std::string(200, '/').c_str(), 0), Status::kInvalidArgument);
  EXPECT_EQ(n.init("/tmp/x", -1), Status::kInvalidArgument);
  EXPECT_FALSE(n.active());
  EXPECT_EQ(n.ready(), Status::kOk);  // inactive: nothing sent, nothing to fail
}

// sd_watchdog_enabled(3): WATCHDOG_USEC is for this process when WATCHDOG_PID is unset or ours.
TEST(ServiceNotifierTest, EnvironmentAsSystemdSetsIt) {
  const std::string path = temp_socket("env");
  Listener l(path);
  ASSERT_TRUE(l.ok());
  ::unsetenv("WATCHDOG_PID");
  ::unsetenv("WATCHDOG_USEC");
  ::unsetenv("NOTIFY_SOCKET");
  {
    ServiceNotifier n;
    ASSERT_EQ(n.init_from_environment(), Status::kOk);
    EXPECT_FALSE(n.active()) << "not started by systemd: inactive";
  }
  ::setenv("NOTIFY_SOCKET", path.c_str(), 1);
  ::setenv("WATCHDOG_USEC", "3000000", 1);
  {
    ServiceNotifier n;
    ASSERT_EQ(n.init_from_environment(), Status::kOk);
    EXPECT_TRUE(n.active());
    EXPECT_EQ(n.watchdog_interval_ns(), 3 * kNsPerS);
  }
  ::setenv("WATCHDOG_PID", std::to_string(::getpid() + 1).c_str(), 1);
  {
    ServiceNotifier n;
    ASSERT_EQ(n.init_from_environment(), Status::kOk);
    EXPECT_EQ(n.watchdog_interval_ns(), 0) << "another process's watchdog";
  }
  ::setenv("WATCHDOG_PID", std::to_string(::getpid()).c_str(), 1);
  ::setenv("WATCHDOG_USEC", "3s", 1);
  {
    ServiceNotifier n;
    EXPECT_EQ(n.init_from_environment(), Status::kInvalidArgument);
  }
  ::unsetenv("WATCHDOG_PID");
  ::unsetenv("WATCHDOG_USEC");
  ::unsetenv("NOTIFY_SOCKET");
}

}  // namespace
}  // namespace dp::hal
