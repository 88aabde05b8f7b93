// One Linux clock id behind the Clock interface: MonotonicClock (control timing) and
// RealtimeClock (the wall clock nodes share, for freshness) differ only in the id.
#pragma once

#include <ctime>

#include "hal/time/clock.hpp"

namespace dp::hal {

/// Reads clock `id` in ns. O(1).
[[nodiscard]] TimeNs posix_clock_now(clockid_t id) noexcept;
/// clock_nanosleep(TIMER_ABSTIME) on `id`, retried on EINTR; kIoError on any other failure,
/// kInvalidArgument for a negative deadline. O(1).
[[nodiscard]] Status posix_clock_sleep_until(clockid_t id, TimeNs deadline_ns) noexcept;

}  // namespace dp::hal
