// ManualClock: a clock that only moves when told to. sleep_until() jumps straight to the
// deadline, so a fixed-rate loop driven by it runs as fast as the CPU allows (lock-step SIL and
// unit tests).
#pragma once

#include "hal/time/clock.hpp"

namespace dp::hal {

class ManualClock final : public Clock {
 public:
  explicit ManualClock(TimeNs start_ns = 0) noexcept : now_ns_{start_ns} {}

  [[nodiscard]] TimeNs now_ns() const noexcept override { return now_ns_; }

  Status sleep_until(TimeNs deadline_ns) noexcept override {
    if (deadline_ns > now_ns_) {
      now_ns_ = deadline_ns;
    }
    return Status::kOk;
  }

  /// Moves time forward by dt_ns (negative steps are refused: the clock is monotonic). O(1).
  Status advance(TimeNs dt_ns) noexcept {
    if (dt_ns < 0) {
      return Status::kInvalidArgument;
    }
    now_ns_ += dt_ns;
    return Status::kOk;
  }

 private:
  TimeNs now_ns_;
};

}  // namespace dp::hal
