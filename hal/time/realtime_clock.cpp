#include "hal/time/realtime_clock.hpp"

#include "hal/time/posix_clock.hpp"

namespace dp::hal {

TimeNs RealtimeClock::now_ns() const noexcept {
  return posix_clock_now(CLOCK_REALTIME);
}

Status RealtimeClock::sleep_until(TimeNs deadline_ns) noexcept {
  return posix_clock_sleep_until(CLOCK_REALTIME, deadline_ns);
}

}  // namespace dp::hal
