#include "hal/time/monotonic_clock.hpp"

#include <cerrno>
#include <ctime>

namespace dp::hal {

TimeNs MonotonicClock::now_ns() const noexcept {
  timespec ts{};
  // CLOCK_MONOTONIC cannot fail with a valid pointer; a zero time would be the visible symptom.
  (void)clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<TimeNs>(ts.tv_sec) * kNsPerS + static_cast<TimeNs>(ts.tv_nsec);
}

Status MonotonicClock::sleep_until(TimeNs deadline_ns) noexcept {
  if (deadline_ns < 0) {
    return Status::kInvalidArgument;
  }
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline_ns / kNsPerS);
  ts.tv_nsec = static_cast<long>(deadline_ns % kNsPerS);
  for (;;) {
    const int rc = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    if (rc == 0) {
      return Status::kOk;
    }
    if (rc != EINTR) {
      return Status::kIoError;
    }
  }
}

}  // namespace dp::hal
