// RealtimeClock: CLOCK_REALTIME, the wall clock the nodes of a bus share (kept by NTP or the
// GNSS time). Not monotonic: NTP may step it. Used only where nodes must agree on the time, the
// freshness values of authenticated frames (firmware/security/frame_auth.hpp); control timing
// stays on MonotonicClock.
#pragma once

#include "hal/time/clock.hpp"

namespace dp::hal {

/// ns since the Unix epoch; sleeps as MonotonicClock does, on CLOCK_REALTIME.
class RealtimeClock final : public Clock {
 public:
  [[nodiscard]] TimeNs now_ns() const noexcept override;
  Status sleep_until(TimeNs deadline_ns) noexcept override;
};

}  // namespace dp::hal
