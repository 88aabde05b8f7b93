// ScaledClock: CLOCK_MONOTONIC run `factor` times faster, for accelerated HIL. The plant process
// and dpfw each use one with the same factor, so 1 s of their time is 1/factor s of wall time
// on both sides of the bus; everything else (loop period, timeouts, frame deadlines, the rx
// timestamps of SocketCanBus) is expressed in this clock and scales with it.
//
// Time starts at 0 when the clock is constructed: now = (monotonic - epoch) * factor.
#pragma once

#include "hal/time/clock.hpp"
#include "hal/time/monotonic_clock.hpp"

namespace dp::hal {

class ScaledClock final : public Clock {
 public:
  /// factor must be finite and in [kMinFactor, kMaxFactor]; check valid() after construction.
  explicit ScaledClock(double factor) noexcept;

  static constexpr double kMinFactor = 0.01;
  static constexpr double kMaxFactor = 1000.0;

  [[nodiscard]] bool valid() const noexcept { return valid_; }
  [[nodiscard]] double factor() const noexcept { return factor_; }

  /// Scaled time since construction, ns. O(1).
  [[nodiscard]] TimeNs now_ns() const noexcept override;
  /// Sleeps on the monotonic clock until the scaled deadline. kInvalidArgument for a negative
  /// deadline or an invalid factor; kIoError if the OS sleep fails. O(1).
  Status sleep_until(TimeNs deadline_ns) noexcept override;

 private:
  MonotonicClock mono_{};
  double factor_{1.0};
  TimeNs epoch_ns_{0};
  bool valid_{false};
};

}  // namespace dp::hal
