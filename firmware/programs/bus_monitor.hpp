// BusMonitor (dpfw, issue 13): every frame of one bus, counted per identifier each second
// (app::BusTalkerCount), on a socket of its own without acceptance filters, in a thread of its
// own (SCHED_OTHER): dpfw's cycle sees only the frames its kernel filters let through, so a node
// flooding any other identifier would go unseen, and reading a flood must not cost the cycle.
// The cycle takes the latest window with latest() (a sequence lock over atomics: no lock, no
// wait) and gives it to DpNode::set_bus_load, whose babbler check raises bus_babbler.
#pragma once

#include <poll.h>

#include <atomic>
#include <cstdint>

#include "firmware/app/bus_load.hpp"
#include "hal/base/status.hpp"
#include "hal/can/socketcan_bus.hpp"
#include "hal/time/clock.hpp"

namespace dp::programs {

class BusMonitor {
 public:
  /// Opens the unfiltered socket (start-up). O(1).
  [[nodiscard]] Status open(const char* interface, const hal::Clock& clock) noexcept {
    hal::SocketCanConfig c{};
    if (c.set_interface(interface) != Status::kOk) {
      return Status::kInvalidArgument;
    }
    clock_ = &clock;
    return bus_.open(c, clock);  // filter_count 0: every data frame
  }
  [[nodiscard]] bool is_open() const noexcept { return bus_.is_open(); }
  [[nodiscard]] int last_errno() const noexcept { return bus_.last_errno(); }

  /// The thread's body until `stop`: waits for frames (20 ms at most), counts them, publishes a
  /// window each second of the clock. O(frames).
  void run(const std::atomic<bool>& stop) noexcept {
    TimeNs start = clock_->now_ns();
    while (!stop.load(std::memory_order_relaxed)) {
      pollfd p{};
      p.fd = bus_.fd();
      p.events = POLLIN;
      (void)::poll(&p, 1, 20);
      hal::CanRxFrame rx{};
      while (bus_.receive(rx) == Status::kOk) {
        count_.count(rx.frame.id, rx.frame.extended);
      }
      const TimeNs now = clock_->now_ns();
      if (now - start >= kNsPerS) {
        publish(count_.take(now - start), now);
        start = now;
      }
    }
  }

  /// The latest window and when it was made; false before the first or while one is being
  /// written (the next cycle takes it). Any thread. O(1).
  [[nodiscard]] bool latest(app::BusLoadReport& out, TimeNs& time_ns) const noexcept {
    const std::uint32_t s1 = seq_.load(std::memory_order_acquire);
    if ((s1 & 1U) != 0U) {
      return false;
    }
    const std::uint64_t a = a_.load(std::memory_order_relaxed);
    const std::uint64_t b = b_.load(std::memory_order_relaxed);
    const TimeNs window = window_ns_.load(std::memory_order_relaxed);
    const TimeNs t = time_ns_.load(std::memory_order_relaxed);
    const std::uint64_t sequence = sequence_.load(std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_acquire);
    if (seq_.load(std::memory_order_relaxed) != s1 || sequence == 0U) {
      return false;
    }
    out = app::BusLoadReport{};
    out.valid = true;
    out.window_ns = window;
    out.frames = static_cast<std::uint32_t>(a & 0xFFFF'FFFFU);
    out.top_frames = static_cast<std::uint32_t>(a >> 32U);
    out.top_id = static_cast<std::uint32_t>(b & 0x1FFF'FFFFU);
    out.top_extended = ((b >> 31U) & 1U) != 0U;
    out.untracked = static_cast<std::uint32_t>(b >> 32U);
    out.sequence = sequence;
    time_ns = t;
    return true;
  }
  [[nodiscard]] const hal::CanBusStats& stats() const noexcept { return bus_.stats(); }

 private:
  void publish(const app::BusLoadReport& r, TimeNs now) noexcept {
    const std::uint32_t s = seq_.load(std::memory_order_relaxed);
    seq_.store(s + 1U, std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_release);
    a_.store(std::uint64_t{r.frames} | (std::uint64_t{r.top_frames} << 32U),
             std::memory_order_relaxed);
    b_.store(std::uint64_t{r.top_id} | (r.top_extended ? (std::uint64_t{1U} << 31U) : 0U) |
                 (std::uint64_t{r.untracked} << 32U),
             std::memory_order_relaxed);
    window_ns_.store(r.window_ns, std::memory_order_relaxed);
    time_ns_.store(now, std::memory_order_relaxed);
    sequence_.store(r.sequence, std::memory_order_relaxed);
    seq_.store(s + 2U, std::memory_order_release);
  }

  hal::SocketCanBus bus_{};
  const hal::Clock* clock_{nullptr};
  app::BusTalkerCount count_{};
  std::atomic<std::uint32_t> seq_{0U};
  std::atomic<std::uint64_t> a_{0U};
  std::atomic<std::uint64_t> b_{0U};
  std::atomic<TimeNs> window_ns_{0};
  std::atomic<TimeNs> time_ns_{0};
  std::atomic<std::uint64_t> sequence_{0U};
};

}  // namespace dp::programs
