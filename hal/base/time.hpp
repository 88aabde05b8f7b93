// Time in the firmware: signed 64-bit nanoseconds on a monotonic clock owned by the HAL
// (hal/time/clock.hpp). Simulated and accelerated clocks use the same type, which is what makes
// lock-step simulation possible.
#pragma once

#include <cstdint>

namespace dp {

using TimeNs = std::int64_t;

inline constexpr TimeNs kNsPerUs = 1'000;
inline constexpr TimeNs kNsPerMs = 1'000'000;
inline constexpr TimeNs kNsPerS = 1'000'000'000;

}  // namespace dp
