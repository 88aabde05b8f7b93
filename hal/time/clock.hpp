// Clock: time is a HAL service (as in ArduPilot's HAL). The firmware never reads the OS clock
// itself, so sim_host can drive it with a simulated or accelerated clock for lock-step runs.
#pragma once

#include "hal/base/status.hpp"
#include "hal/base/time.hpp"

namespace dp::hal {

class Clock {
 public:
  Clock() = default;
  Clock(const Clock&) = delete;
  Clock& operator=(const Clock&) = delete;
  Clock(Clock&&) = delete;
  Clock& operator=(Clock&&) = delete;
  virtual ~Clock() = default;

  /// Monotonic time in nanoseconds. Never goes backwards. O(1).
  [[nodiscard]] virtual TimeNs now_ns() const noexcept = 0;

  /// Blocks until now_ns() >= deadline_ns (an absolute deadline, so periodic loops do not
  /// accumulate drift). Returns at once if the deadline has passed. O(1).
  virtual Status sleep_until(TimeNs deadline_ns) noexcept = 0;
};

}  // namespace dp::hal
