// systemd's service notification protocol (sd_notify(3), "Type=notify"): short datagrams such as
// "READY=1", "WATCHDOG=1" and "STOPPING=1" to the AF_UNIX socket named by $NOTIFY_SOCKET (a path,
// or "@name" in the abstract namespace). Written against the documented protocol, no libsystemd.
// Without $NOTIFY_SOCKET (not started by systemd) the notifier is inactive and every call is a
// no-op returning kOk. Sends never block (MSG_DONTWAIT): safe from the control loop.
#pragma once

#include <array>
#include <cstddef>

#include "hal/base/event_counter.hpp"
#include "hal/base/status.hpp"
#include "hal/base/time.hpp"

namespace dp::hal {

struct ServiceNotifierCounters {
  EventCounter sent;           ///< datagrams the socket took
  EventCounter send_failures;  ///< sendto() refused (socket gone, queue full): never blocks
};

class ServiceNotifier {
 public:
  ServiceNotifier() noexcept = default;
  ServiceNotifier(const ServiceNotifier&) = delete;
  ServiceNotifier& operator=(const ServiceNotifier&) = delete;
  ServiceNotifier(ServiceNotifier&&) = delete;
  ServiceNotifier& operator=(ServiceNotifier&&) = delete;
  ~ServiceNotifier() noexcept;

  /// From the environment: $NOTIFY_SOCKET, and the watchdog interval from $WATCHDOG_USEC when
  /// $WATCHDOG_PID is unset or this process's pid (sd_watchdog_enabled(3)). No $NOTIFY_SOCKET:
  /// inactive, kOk. kInvalidArgument: a socket name that is empty, too long or neither a path nor
  /// "@name", or a malformed $WATCHDOG_USEC; kIoError: socket() failed. O(1).
  [[nodiscard]] Status init_from_environment() noexcept;

  /// The same with the socket and the watchdog interval given (0 = none), for tests. O(1).
  [[nodiscard]] Status init(const char* socket_name, TimeNs watchdog_interval_ns) noexcept;

  [[nodiscard]] bool active() const noexcept { return fd_ >= 0; }
  /// The supervisor's watchdog interval; 0 when it asked for none. Ping at least twice per it.
  [[nodiscard]] TimeNs watchdog_interval_ns() const noexcept { return watchdog_ns_; }

  /// "READY=1": initialisation done. O(1).
  [[nodiscard]] Status ready() noexcept { return send("READY=1"); }
  /// "WATCHDOG=1": the service is alive. O(1).
  [[nodiscard]] Status watchdog() noexcept { return send("WATCHDOG=1"); }
  /// "STOPPING=1": a clean stop has begun. O(1).
  [[nodiscard]] Status stopping() noexcept { return send("STOPPING=1"); }
  /// Any state text (e.g. "STATUS=..."), at most 255 bytes. kIoError if the socket refused it
  /// (counted); kOk and nothing sent when inactive. O(length).
  [[nodiscard]] Status send(const char* text) noexcept;

  [[nodiscard]] const ServiceNotifierCounters& counters() const noexcept { return counters_; }

 private:
  int fd_{-1};
  std::array<char, 108> path_{};  // sockaddr_un::sun_path
  std::size_t path_len_{0U};      // bytes of path_ used (abstract: from the leading NUL)
  TimeNs watchdog_ns_{0};
  ServiceNotifierCounters counters_{};
};

}  // namespace dp::hal
