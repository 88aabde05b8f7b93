// TxQueue: a fixed-capacity transmit queue ordered as the bus arbitrates (lower identifier
// first, FIFO among equal identifiers), with a deadline per frame. No heap.
#pragma once

#include <array>
#include <cstddef>

#include "hal/base/status.hpp"
#include "hal/base/time.hpp"
#include "hal/can/can_frame.hpp"

namespace dp::hal {

struct TxItem {
  CanFrame frame{};
  TimeNs deadline_ns{0};
};

template <std::size_t Capacity>
class TxQueue {
  static_assert(Capacity > 0U, "TxQueue needs room for at least one frame");

 public:
  /// Inserts by arbitration priority. O(Capacity). kCapacityExceeded when full.
  Status push(const TxItem& item) noexcept {
    if (size_ == Capacity) {
      return Status::kCapacityExceeded;
    }
    std::size_t pos = size_;
    const std::uint32_t key = arbitration_key(item.frame);
    while (pos > 0U && arbitration_key(items_[pos - 1U].frame) > key) {
      items_[pos] = items_[pos - 1U];
      --pos;
    }
    items_[pos] = item;
    ++size_;
    return Status::kOk;
  }

  /// The highest-priority frame; only valid when !empty(). O(1).
  [[nodiscard]] const TxItem& front() const noexcept { return items_[0]; }

  /// Removes front(). O(Capacity).
  void pop() noexcept {
    if (size_ == 0U) {
      return;
    }
    for (std::size_t i = 1U; i < size_; ++i) {
      items_[i - 1U] = items_[i];
    }
    --size_;
  }

  /// Removes every frame whose deadline is at or before now_ns; returns how many. O(Capacity).
  std::size_t drop_expired(TimeNs now_ns) noexcept {
    std::size_t kept = 0U;
    for (std::size_t i = 0U; i < size_; ++i) {
      if (items_[i].deadline_ns > now_ns) {
        items_[kept++] = items_[i];
      }
    }
    const std::size_t dropped = size_ - kept;
    size_ = kept;
    return dropped;
  }

  [[nodiscard]] bool empty() const noexcept { return size_ == 0U; }
  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] static constexpr std::size_t capacity() noexcept { return Capacity; }

 private:
  // CAN arbitration: a standard frame beats an extended one with the same 11 base bits, so
  // compare the 11 base bits first, then the frame format, then the 18 extension bits.
  static constexpr std::uint32_t arbitration_key(const CanFrame& f) noexcept {
    if (!f.extended) {
      return (f.id & kCanStdIdMask) << 19U;
    }
    const std::uint32_t base = (f.id >> 18U) & kCanStdIdMask;
    const std::uint32_t ext = f.id & 0x3FFFFU;
    return (base << 19U) | (1U << 18U) | ext;
  }

  std::array<TxItem, Capacity> items_{};
  std::size_t size_{0U};
};

}  // namespace dp::hal
