// LoopTimer: the fixed-rate schedule of the control loop on absolute deadlines (no drift).
//
// Each cycle: sleep_until(next_wakeup_ns()), on_wake(now), work, on_cycle_end(now).
// A cycle that ends after the next deadline is an overrun. The loop then re-phases: the next
// wake-up is the first slot of the original grid after `now`, and the skipped slots are counted
// as slips, instead of running the missed cycles back to back (bursting), which would feed the
// controller stale-timed inputs and flood the bus.
#pragma once

#include <cstdint>

#include "firmware/app/latency_histogram.hpp"
#include "hal/base/event_counter.hpp"
#include "hal/base/status.hpp"
#include "hal/base/time.hpp"

namespace dp::app {

class LoopTimer {
 public:
  /// kInvalidArgument unless 0 < period. The first wake-up is at start_ns. O(1).
  Status init(TimeNs period_ns, TimeNs start_ns) noexcept;

  [[nodiscard]] TimeNs next_wakeup_ns() const noexcept { return next_ns_; }
  [[nodiscard]] TimeNs period_ns() const noexcept { return period_ns_; }

  /// Records the wake-up lateness (now - scheduled). O(1).
  void on_wake(TimeNs now_ns) noexcept;
  /// Records the cycle time and schedules the next wake-up (re-phasing after an overrun). O(1).
  void on_cycle_end(TimeNs now_ns) noexcept;

  [[nodiscard]] std::uint64_t cycles() const noexcept { return cycles_; }
  [[nodiscard]] const EventCounter& overruns() const noexcept { return overruns_; }
  [[nodiscard]] const EventCounter& slips() const noexcept { return slips_; }
  [[nodiscard]] const LatencyHistogram& cycle_time() const noexcept { return cycle_time_; }
  [[nodiscard]] const LatencyHistogram& lateness() const noexcept { return lateness_; }
  /// Time between consecutive wake-ups (PX4's interval counter). O(1).
  [[nodiscard]] const LatencyHistogram& interval() const noexcept { return interval_; }

 private:
  TimeNs period_ns_{0};
  TimeNs origin_ns_{0};
  TimeNs next_ns_{0};
  TimeNs wake_ns_{-1};
  TimeNs last_wake_ns_{-1};
  std::uint64_t cycles_{0U};
  EventCounter overruns_{};
  EventCounter slips_{};
  LatencyHistogram cycle_time_{};
  LatencyHistogram lateness_{};
  LatencyHistogram interval_{};
};

}  // namespace dp::app
