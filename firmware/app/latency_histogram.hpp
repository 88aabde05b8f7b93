// LatencyHistogram: percentiles of cycle time and wake-up lateness without storing samples.
// Fixed bins, 1 us wide up to 1 ms, then 16 log-spaced bins per octave up to ~67 s; worst-case
// relative error of a percentile above 1 ms is 1/16 octave (4.4 %). No heap, O(1) add,
// O(bins) percentile.
#pragma once

#include <array>
#include <cstdint>

#include "hal/base/time.hpp"

namespace dp::app {

class LatencyHistogram {
 public:
  static constexpr std::size_t kLinearBins = 1000U;  // 0..999 us, 1 us each
  static constexpr std::size_t kOctaves = 16U;       // 1 ms .. 65.5 s
  static constexpr std::size_t kBinsPerOctave = 16U;
  static constexpr std::size_t kBins = kLinearBins + kOctaves * kBinsPerOctave + 1U;  // + overflow

  /// O(1). Negative durations count as zero.
  void add(TimeNs duration_ns) noexcept;
  /// Upper edge of the bin holding the p-quantile (0 < p <= 1), in microseconds; 0 when empty.
  [[nodiscard]] double percentile_us(double p) const noexcept;
  [[nodiscard]] std::uint64_t count() const noexcept { return count_; }
  [[nodiscard]] double max_us() const noexcept { return static_cast<double>(max_ns_) / 1e3; }
  void clear() noexcept;

 private:
  static std::size_t bin_of(std::int64_t us) noexcept;
  static double upper_edge_us(std::size_t bin) noexcept;

  std::array<std::uint32_t, kBins> bins_{};
  std::uint64_t count_{0U};
  TimeNs max_ns_{0};
};

}  // namespace dp::app
