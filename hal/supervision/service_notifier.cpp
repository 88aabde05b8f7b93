#include "hal/supervision/service_notifier.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstddef>
#include <cstdlib>
#include <cstring>

namespace dp::hal {

namespace {

// A whole decimal number of at most 18 digits (no sign, no spaces); false otherwise.
bool parse_decimal(const char* text, long long& out) noexcept {
  if (text == nullptr || text[0] == '\0') {
    return false;
  }
  long long v = 0;
  std::size_t n = 0U;
  for (const char* p = text; *p != '\0'; ++p, ++n) {
    if (*p < '0' || *p > '9' || n >= 18U) {
      return false;
    }
    v = v * 10 + (*p - '0');
  }
  out = v;
  return true;
}

}  // namespace

ServiceNotifier::~ServiceNotifier() noexcept {
  if (fd_ >= 0) {
    (void)::close(fd_);
  }
}

Status ServiceNotifier::init_from_environment() noexcept {
  const char* name = std::getenv("NOTIFY_SOCKET");
  if (name == nullptr) {
    return Status::kOk;  // not supervised: inactive
  }
  TimeNs interval = 0;
  const char* usec = std::getenv("WATCHDOG_USEC");
  const char* pid = std::getenv("WATCHDOG_PID");
  long long us = 0;
  long long for_pid = 0;
  const bool for_us = pid == nullptr || (parse_decimal(pid, for_pid) && for_pid == ::getpid());
  if (usec != nullptr && for_us) {
    if (!parse_decimal(usec, us) || us == 0) {
      return Status::kInvalidArgument;
    }
    interval = static_cast<TimeNs>(us) * 1000;
  }
  return init(name, interval);
}

Status ServiceNotifier::init(const char* socket_name, TimeNs watchdog_interval_ns) noexcept {
  if (socket_name == nullptr || watchdog_interval_ns < 0) {
    return Status::kInvalidArgument;
  }
  const std::size_t n = std::strlen(socket_name);
  if (n < 2U || n >= path_.size() || (socket_name[0] != '/' && socket_name[0] != '@')) {
    return Status::kInvalidArgument;
  }
  path_.fill('\0');
  std::memcpy(path_.data(), socket_name, n);
  if (path_[0] == '@') {
    path_[0] = '\0';  // abstract namespace: the name's bytes after a leading NUL
  }
  path_len_ = n;
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd < 0) {
    return Status::kIoError;
  }
  if (fd_ >= 0) {
    (void)::close(fd_);
  }
  fd_ = fd;
  watchdog_ns_ = watchdog_interval_ns;
  return Status::kOk;
}

Status ServiceNotifier::send(const char* text) noexcept {
  if (fd_ < 0) {
    return Status::kOk;
  }
  const std::size_t len = std::strlen(text);
  if (len == 0U || len > 255U) {
    return Status::kInvalidArgument;
  }
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::memcpy(&addr.sun_path[0], path_.data(), path_len_);
  const auto addr_len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + path_len_);
  // sockaddr_un -> sockaddr is the documented sockets idiom.
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-reinterpret-cast)
  const auto* to = reinterpret_cast<const sockaddr*>(&addr);
  const ssize_t r = ::sendto(fd_, text, len, MSG_DONTWAIT | MSG_NOSIGNAL, to, addr_len);
  if (r != static_cast<ssize_t>(len)) {
    counters_.send_failures.increment();
    return Status::kIoError;
  }
  counters_.sent.increment();
  return Status::kOk;
}

}  // namespace dp::hal
