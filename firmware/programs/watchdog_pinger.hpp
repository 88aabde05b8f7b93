// The watchdog pings of dpfw's control loop (systemd WatchdogSec, issue 15): one per half of the
// supervisor's interval (real monotonic time, not the scaled clock), withheld when the loop
// overran since the previous half-interval, so a loop that overruns in two half-intervals in a
// row, or hangs, lets the supervisor's watchdog fire and restart dpfw (the drives ramp to zero on
// their command timeout meanwhile). No heap, O(1) per cycle.
#pragma once

#include <cstdint>

#include "hal/base/event_counter.hpp"
#include "hal/base/status.hpp"
#include "hal/base/time.hpp"
#include "hal/supervision/service_notifier.hpp"

namespace dp::programs {

struct WatchdogPinger {
  TimeNs half_ns{0};
  TimeNs next_ns{0};
  std::uint32_t overruns_seen{0U};
  EventCounter pings;     ///< WATCHDOG=1 sent
  EventCounter withheld;  ///< half-intervals with an overrun: no ping

  /// interval_ns 0 (no watchdog requested): on_cycle never pings. O(1).
  void start(TimeNs interval_ns, TimeNs now, std::uint32_t overruns) noexcept {
    half_ns = interval_ns / 2;
    next_ns = now + half_ns;
    overruns_seen = overruns;
  }

  /// Once per cycle, with the real monotonic time and the loop timer's overrun count. O(1).
  void on_cycle(hal::ServiceNotifier& n, TimeNs now, std::uint32_t overruns) noexcept {
    if (half_ns <= 0 || now < next_ns) {
      return;
    }
    next_ns = now + half_ns;
    if (overruns != overruns_seen) {
      overruns_seen = overruns;
      withheld.increment();
      return;
    }
    if (n.watchdog() == Status::kOk) {
      pings.increment();
    }
  }
};

}  // namespace dp::programs
