#include "hal/time/scaled_clock.hpp"

#include <cmath>

namespace dp::hal {

ScaledClock::ScaledClock(double factor) noexcept
    : factor_{factor},
      epoch_ns_{mono_.now_ns()},
      valid_{std::isfinite(factor) && factor >= kMinFactor && factor <= kMaxFactor} {}

TimeNs ScaledClock::now_ns() const noexcept {
  const auto wall = static_cast<double>(mono_.now_ns() - epoch_ns_);
  return static_cast<TimeNs>(wall * factor_);
}

Status ScaledClock::sleep_until(TimeNs deadline_ns) noexcept {
  if (!valid_ || deadline_ns < 0) {
    return Status::kInvalidArgument;
  }
  // Round the wall deadline up so that now_ns() >= deadline_ns holds on return.
  const double wall = std::ceil(static_cast<double>(deadline_ns) / factor_);
  return mono_.sleep_until(epoch_ns_ + static_cast<TimeNs>(wall));
}

}  // namespace dp::hal
