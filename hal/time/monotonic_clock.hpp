// MonotonicClock: the Linux CLOCK_MONOTONIC clock, sleeping with clock_nanosleep(TIMER_ABSTIME).
#pragma once

#include "hal/time/clock.hpp"

namespace dp::hal {

class MonotonicClock final : public Clock {
 public:
  [[nodiscard]] TimeNs now_ns() const noexcept override;
  /// Retries on EINTR; kIoError on any other failure.
  Status sleep_until(TimeNs deadline_ns) noexcept override;
};

}  // namespace dp::hal
