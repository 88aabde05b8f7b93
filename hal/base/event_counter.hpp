// EventCounter: a count of dropped, rejected or failed things.
//
// As in libcanard, error counters never decrease: there is no reset or decrement, and the count
// saturates at the maximum instead of wrapping back to a small number that would hide a flood.
#pragma once

#include <cstdint>
#include <limits>

namespace dp {

class EventCounter {
 public:
  /// Adds one. O(1).
  constexpr void increment() noexcept {
    if (count_ != std::numeric_limits<std::uint32_t>::max()) {
      ++count_;
    }
  }
  /// Adds n, saturating. O(1).
  constexpr void add(std::uint32_t n) noexcept {
    const std::uint32_t room = std::numeric_limits<std::uint32_t>::max() - count_;
    count_ = (n > room) ? std::numeric_limits<std::uint32_t>::max() : count_ + n;
  }
  [[nodiscard]] constexpr std::uint32_t value() const noexcept { return count_; }

 private:
  std::uint32_t count_{0};
};

}  // namespace dp
