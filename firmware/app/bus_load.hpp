// Bus load per identifier (issue 13: a babbling node). dpfw's kernel filters let through only
// the frames it decodes, so a node flooding any other identifier is invisible to the cycle; a
// monitor reads every frame of the bus on its own socket (dpfw's bus monitor thread), counts
// them per identifier over a window with BusTalkerCount, and hands the cycle a BusLoadReport.
// BabblerCheck raises when one identifier sends far faster than any frame of the DBC does.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/base/event_counter.hpp"
#include "hal/base/status.hpp"
#include "hal/base/time.hpp"

namespace dp::app {

/// One window of a bus: every frame seen, and the identifier that sent most of them.
struct BusLoadReport {
  bool valid{false};
  TimeNs window_ns{0};           ///< the window's length (the monitor's clock)
  std::uint32_t frames{0U};      ///< every frame in the window
  std::uint32_t top_id{0U};      ///< the identifier with the most frames (CAN id)
  bool top_extended{false};      ///< top_id is a 29-bit identifier
  std::uint32_t top_frames{0U};  ///< its frames in the window
  std::uint32_t untracked{0U};   ///< frames of identifiers beyond the table (counted, not ranked)
  std::uint64_t sequence{0U};    ///< 1, 2, ... per window
  [[nodiscard]] double top_rate_hz() const noexcept {
    return window_ns > 0 ? static_cast<double>(top_frames) * 1e9 / static_cast<double>(window_ns)
                         : 0.0;
  }
  [[nodiscard]] double rate_hz() const noexcept {
    return window_ns > 0 ? static_cast<double>(frames) * 1e9 / static_cast<double>(window_ns) : 0.0;
  }
};

/// Frames per identifier over one window, fixed storage (an open-addressing table of
/// kSlots identifiers: a bus of the DBC has under 100; a flood of random identifiers fills the
/// table and the rest are counted as untracked).
class BusTalkerCount {
 public:
  static constexpr std::size_t kSlots = 512U;
  /// One frame. O(1) on average, O(kProbe) worst case.
  void count(std::uint32_t id, bool extended) noexcept;
  /// The window's report (valid, with `window_ns`), and a new window. O(kSlots).
  [[nodiscard]] BusLoadReport take(TimeNs window_ns) noexcept;

 private:
  static constexpr std::size_t kProbe = 8U;
  struct Slot {
    std::uint32_t key{0U};  ///< id | bit 31 for extended, + 1 (0 = empty)
    std::uint32_t frames{0U};
  };
  std::array<Slot, kSlots> slots_{};
  std::uint32_t frames_{0U};
  std::uint32_t untracked_{0U};
  std::uint64_t sequence_{0U};
};

struct BabblerCheckConfig {
  /// One identifier faster than this is a babbler. The DBC's fastest frame is 10 Hz per
  /// identifier (100 ms cycles; a GNSS fast packet is 7 frames at 1 Hz, dpfw's alert events at
  /// most 4 per cycle): 100 frames/s is 10 times that and 4 % of a 250 kbit/s bus. > 0.
  double max_frames_per_s{100.0};
  /// Raised, the alarm stays until the bus has been below the limit for this long. >= 0.
  TimeNs hold_ns{10 * kNsPerS};
  /// A report older than this is no report (the monitor stopped): nothing is judged. > 0.
  TimeNs stale_ns{3 * kNsPerS};
};

struct BabblerCounters {
  EventCounter windows;  ///< reports judged
  EventCounter flooded;  ///< reports with an identifier above the limit
  EventCounter stale;    ///< cycles whose last report was too old to judge
};

/// One bus. update() each cycle with the latest report: true while a babbler is seen (or held).
class BabblerCheck {
 public:
  [[nodiscard]] Status init(const BabblerCheckConfig& cfg) noexcept;
  /// O(1).
  bool update(const BusLoadReport& r, TimeNs report_time_ns, TimeNs now_ns) noexcept;
  [[nodiscard]] bool babbling() const noexcept { return on_; }
  /// The identifier of the last report above the limit.
  [[nodiscard]] std::uint32_t last_id() const noexcept { return last_id_; }
  [[nodiscard]] bool last_extended() const noexcept { return last_extended_; }
  [[nodiscard]] double last_rate_hz() const noexcept { return last_rate_hz_; }
  [[nodiscard]] const BabblerCounters& counters() const noexcept { return counters_; }

 private:
  BabblerCheckConfig cfg_{};
  std::uint64_t seen_{0U};
  bool on_{false};
  TimeNs last_flood_ns_{-1};
  std::uint32_t last_id_{0U};
  bool last_extended_{false};
  double last_rate_hz_{0.0};
  BabblerCounters counters_{};
};

}  // namespace dp::app
