// FrameLossCheck (issue 13: one fault, one alert): a bus that loses frames. A failing
// transceiver, a bad termination, a loaded gateway lose frames of every stream on the bus;
// without this check the operator gets the timeouts of whichever sensors or thrusters lose a
// few frames in a row, one alert each, and no word on the bus. The decoder counts the frames
// that never came in its sequenced streams (the sensors' NMEA 2000 SIDs,
// protocol/sid_sequence.hpp; the control frames' E2E counters) and the frames that did; this
// check raises when the lost share over a sliding window exceeds a limit. A device that fails
// and sends nothing loses no frames in this sense (its own timeout reports it), so one dead
// sensor is never a bus fault. O(1) per cycle, no heap.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/base/event_counter.hpp"
#include "hal/base/status.hpp"
#include "hal/base/time.hpp"

namespace dp::app {

struct FrameLossCheckConfig {
  /// Raised when lost / (received + lost) over the window exceeds this. (0, 1).
  double max_loss_ratio{0.03};
  /// The sliding window (kept in kSlices slices). > 0.
  TimeNs window_ns{5 * kNsPerS};
  /// A window with fewer expected frames (received + lost) is not judged. >= 1.
  std::uint32_t min_frames{100U};
  /// Raised, the alarm stays until no window has been above the limit for this long. >= 0.
  TimeNs hold_ns{10 * kNsPerS};
};

struct FrameLossCounters {
  EventCounter judged;  ///< cycles with a window of at least min_frames
  EventCounter lossy;   ///< of those, cycles above the limit
};

/// One bus. update() each cycle with the bus's totals (never decreasing); true while the loss
/// is above the limit or held.
class FrameLossCheck {
 public:
  static constexpr std::size_t kSlices = 5U;

  /// kInvalidArgument for a configuration outside the ranges above. O(1).
  [[nodiscard]] Status init(const FrameLossCheckConfig& cfg) noexcept;
  /// O(1).
  bool update(std::uint64_t received_total, std::uint64_t lost_total, TimeNs now_ns) noexcept;
  /// Forgets the window: the next update starts a new one (the frames counted so far, lost or
  /// not, are judged no more). After a stall of this node its own socket dropped the frames of
  /// its gap, and its queue holds the backlog: those losses are its own, not the bus's. A
  /// standing alarm keeps its hold. O(1).
  void restart() noexcept { count_ = 0U; }
  [[nodiscard]] bool lossy() const noexcept { return on_; }
  /// The loss ratio of the last judged window (0 before the first).
  [[nodiscard]] double last_ratio() const noexcept { return last_ratio_; }
  /// The largest ratio judged since the alarm last rose (0 while it never did).
  [[nodiscard]] double peak_ratio() const noexcept { return peak_ratio_; }
  [[nodiscard]] const FrameLossCounters& counters() const noexcept { return counters_; }

 private:
  struct Snapshot {
    TimeNs time_ns{0};
    std::uint64_t received{0U};
    std::uint64_t lost{0U};
  };
  FrameLossCheckConfig cfg_{};
  std::array<Snapshot, kSlices + 1U> ring_{};
  std::size_t count_{0U};   ///< snapshots held (<= ring size)
  std::size_t newest_{0U};  ///< index of the newest
  TimeNs last_lossy_ns_{-1};
  bool on_{false};
  double last_ratio_{0.0};
  double peak_ratio_{0.0};
  FrameLossCounters counters_{};
};

}  // namespace dp::app
