// A single-producer single-consumer ring of text records: the control cycle formats a record
// into a free slot (no heap, no system call, never blocks) and a low-priority thread writes the
// records out (dpfw's CSV log and its alert/mode event lines, dpfw_main.cpp). A full ring drops
// the record; the producer counts it. Capacity: Slots records of at most Bytes - 1 characters.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>

namespace dp::programs {

template <std::size_t Slots, std::size_t Bytes>
class RecordRing {
  static_assert(Slots >= 2U && Bytes >= 2U);

 public:
  /// Producer: the slot to fill (Bytes characters), or nullptr when the ring is full. O(1).
  [[nodiscard]] char* begin_write() noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) >= Slots) {
      return nullptr;
    }
    return slots_[head % Slots].data();
  }
  /// Producer: publishes the slot of begin_write() with `length` characters. O(1).
  void commit(std::size_t length) noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    lengths_[head % Slots] = length < Bytes ? length : Bytes - 1U;
    head_.store(head + 1U, std::memory_order_release);
  }
  /// Consumer: the oldest record (and its length), or nullptr when empty. O(1).
  [[nodiscard]] const char* front(std::size_t& length) const noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) {
      return nullptr;
    }
    length = lengths_[tail % Slots];
    return slots_[tail % Slots].data();
  }
  /// Consumer: frees the record of front(). O(1).
  void pop() noexcept {
    tail_.store(tail_.load(std::memory_order_relaxed) + 1U, std::memory_order_release);
  }

 private:
  std::array<std::array<char, Bytes>, Slots> slots_{};
  std::array<std::size_t, Slots> lengths_{};
  std::atomic<std::size_t> head_{0U};  ///< written by the producer only
  std::atomic<std::size_t> tail_{0U};  ///< written by the consumer only
};

}  // namespace dp::programs
