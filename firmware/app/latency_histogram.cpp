#include "firmware/app/latency_histogram.hpp"

#include <cmath>

namespace dp::app {

std::size_t LatencyHistogram::bin_of(std::int64_t us) noexcept {
  if (us < static_cast<std::int64_t>(kLinearBins)) {
    return static_cast<std::size_t>(us < 0 ? 0 : us);
  }
  // Octave o covers [1000 * 2^o, 1000 * 2^(o+1)) us, split into kBinsPerOctave log steps.
  const double octaves = std::log2(static_cast<double>(us) / static_cast<double>(kLinearBins));
  const auto idx = static_cast<std::size_t>(octaves * static_cast<double>(kBinsPerOctave));
  const std::size_t bin = kLinearBins + idx;
  return bin < kBins - 1U ? bin : kBins - 1U;
}

double LatencyHistogram::upper_edge_us(std::size_t bin) noexcept {
  if (bin < kLinearBins) {
    return static_cast<double>(bin + 1U);
  }
  const double k = static_cast<double>(bin - kLinearBins + 1U);
  return static_cast<double>(kLinearBins) * std::exp2(k / static_cast<double>(kBinsPerOctave));
}

void LatencyHistogram::add(TimeNs duration_ns) noexcept {
  const TimeNs d = duration_ns < 0 ? 0 : duration_ns;
  const std::size_t b = bin_of(d / kNsPerUs);
  if (bins_[b] != UINT32_MAX) {
    ++bins_[b];
  }
  ++count_;
  if (d > max_ns_) {
    max_ns_ = d;
  }
}

double LatencyHistogram::percentile_us(double p) const noexcept {
  if (count_ == 0U || !(p > 0.0)) {
    return 0.0;
  }
  const double target = std::ceil(p * static_cast<double>(count_));
  // A bin's upper edge bounds its samples; the largest sample bounds them too (without the
  // clamp a p50 could read above the max: 103071 us against a 100002 us maximum).
  const double max_us = static_cast<double>(max_ns_) / static_cast<double>(kNsPerUs);
  std::uint64_t seen = 0U;
  for (std::size_t b = 0U; b < kBins; ++b) {
    seen += bins_[b];
    if (static_cast<double>(seen) >= target) {
      return std::fmin(upper_edge_us(b), max_us);
    }
  }
  return std::fmin(upper_edge_us(kBins - 1U), max_us);
}

void LatencyHistogram::clear() noexcept {
  bins_.fill(0U);
  count_ = 0U;
  max_ns_ = 0;
}

}  // namespace dp::app
