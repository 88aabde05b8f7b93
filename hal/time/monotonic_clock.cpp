#include "hal/time/monotonic_clock.hpp"

#include <cerrno>

#include "hal/time/posix_clock.hpp"

namespace dp::hal {

TimeNs posix_clock_now(clockid_t id) noexcept {
  timespec ts{};
  // clock_gettime cannot fail with a valid id and pointer; a zero time would be the symptom.
  (void)clock_gettime(id, &ts);
  return static_cast<TimeNs>(ts.tv_sec) * kNsPerS + static_cast<TimeNs>(ts.tv_nsec);
}

Status posix_clock_sleep_until(clockid_t id, TimeNs deadline_ns) noexcept {
  if (deadline_ns < 0) {
    return Status::kInvalidArgument;
  }
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline_ns / kNsPerS);
  ts.tv_nsec = static_cast<long>(deadline_ns % kNsPerS);
  for (;;) {
    const int rc = clock_nanosleep(id, TIMER_ABSTIME, &ts, nullptr);
    if (rc == 0) {
      return Status::kOk;
    }
    if (rc != EINTR) {
      return Status::kIoError;
    }
  }
}

TimeNs MonotonicClock::now_ns() const noexcept {
  return posix_clock_now(CLOCK_MONOTONIC);
}

Status MonotonicClock::sleep_until(TimeNs deadline_ns) noexcept {
  return posix_clock_sleep_until(CLOCK_MONOTONIC, deadline_ns);
}

}  // namespace dp::hal
