#include "firmware/app/frame_loss_check.hpp"

#include <cmath>

namespace dp::app {

Status FrameLossCheck::init(const FrameLossCheckConfig& cfg) noexcept {
  if (!(std::isfinite(cfg.max_loss_ratio) && cfg.max_loss_ratio > 0.0 &&
        cfg.max_loss_ratio < 1.0) ||
      cfg.window_ns <= 0 || cfg.min_frames < 1U || cfg.hold_ns < 0) {
    return Status::kInvalidArgument;
  }
  cfg_ = cfg;
  count_ = 0U;
  newest_ = 0U;
  last_lossy_ns_ = -1;
  on_ = false;
  last_ratio_ = 0.0;
  peak_ratio_ = 0.0;
  return Status::kOk;
}

bool FrameLossCheck::update(std::uint64_t received_total, std::uint64_t lost_total,
                            TimeNs now_ns) noexcept {
  // A snapshot per slice; the oldest of the ring is one window (to one slice more) ago.
  const TimeNs slice = cfg_.window_ns / static_cast<TimeNs>(kSlices);
  if (count_ == 0U || now_ns - ring_[newest_].time_ns >= slice) {
    newest_ = count_ == 0U ? 0U : (newest_ + 1U) % ring_.size();
    ring_[newest_] = Snapshot{now_ns, received_total, lost_total};
    if (count_ < ring_.size()) {
      ++count_;
    }
  }
  const Snapshot& oldest = ring_[(newest_ + ring_.size() + 1U - count_) % ring_.size()];
  // Totals never decrease (EventCounter); a smaller one is a caller's reset: judge nothing.
  if (received_total >= oldest.received && lost_total >= oldest.lost) {
    const std::uint64_t lost = lost_total - oldest.lost;
    const std::uint64_t expected = received_total - oldest.received + lost;
    if (expected >= cfg_.min_frames) {
      counters_.judged.increment();
      last_ratio_ = static_cast<double>(lost) / static_cast<double>(expected);
      if (last_ratio_ > cfg_.max_loss_ratio) {
        counters_.lossy.increment();
        if (!on_) {
          peak_ratio_ = 0.0;
        }
        last_lossy_ns_ = now_ns;
        peak_ratio_ = last_ratio_ > peak_ratio_ ? last_ratio_ : peak_ratio_;
      }
    }
  }
  on_ = last_lossy_ns_ >= 0 && now_ns - last_lossy_ns_ <= cfg_.hold_ns;
  return on_;
}

}  // namespace dp::app
