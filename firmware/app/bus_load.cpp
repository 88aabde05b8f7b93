#include "firmware/app/bus_load.hpp"

#include <cmath>

namespace dp::app {

void BusTalkerCount::count(std::uint32_t id, bool extended) noexcept {
  ++frames_;
  const std::uint32_t key = ((id & 0x1FFF'FFFFU) | (extended ? 0x8000'0000U : 0U)) + 1U;
  // Fibonacci hashing of the key onto the table; linear probing over kProbe slots.
  const std::size_t start = static_cast<std::size_t>((key * 2654435769U) >> 23U) % kSlots;
  for (std::size_t i = 0U; i < kProbe; ++i) {
    Slot& s = slots_[(start + i) % kSlots];
    if (s.key == key) {
      ++s.frames;
      return;
    }
    if (s.key == 0U) {
      s.key = key;
      s.frames = 1U;
      return;
    }
  }
  ++untracked_;
}

BusLoadReport BusTalkerCount::take(TimeNs window_ns) noexcept {
  BusLoadReport r{};
  r.valid = true;
  r.window_ns = window_ns;
  r.frames = frames_;
  r.untracked = untracked_;
  for (Slot& s : slots_) {
    if (s.key != 0U && s.frames > r.top_frames) {
      r.top_frames = s.frames;
      r.top_id = (s.key - 1U) & 0x1FFF'FFFFU;
      r.top_extended = ((s.key - 1U) & 0x8000'0000U) != 0U;
    }
    s = Slot{};
  }
  r.sequence = ++sequence_;
  frames_ = 0U;
  untracked_ = 0U;
  return r;
}

Status BabblerCheck::init(const BabblerCheckConfig& cfg) noexcept {
  if (!(std::isfinite(cfg.max_frames_per_s) && cfg.max_frames_per_s > 0.0) || cfg.hold_ns < 0 ||
      cfg.stale_ns <= 0) {
    return Status::kInvalidArgument;
  }
  cfg_ = cfg;
  seen_ = 0U;
  on_ = false;
  last_flood_ns_ = -1;
  return Status::kOk;
}

bool BabblerCheck::update(const BusLoadReport& r, TimeNs report_time_ns, TimeNs now_ns) noexcept {
  if (r.valid && r.sequence != seen_ && now_ns - report_time_ns <= cfg_.stale_ns) {
    seen_ = r.sequence;
    counters_.windows.increment();
    if (r.top_rate_hz() > cfg_.max_frames_per_s) {
      counters_.flooded.increment();
      last_flood_ns_ = now_ns;
      last_id_ = r.top_id;
      last_extended_ = r.top_extended;
      last_rate_hz_ = r.top_rate_hz();
    }
  } else if (r.valid && now_ns - report_time_ns > cfg_.stale_ns) {
    counters_.stale.increment();
  }
  on_ = last_flood_ns_ >= 0 && now_ns - last_flood_ns_ <= cfg_.hold_ns;
  return on_;
}

}  // namespace dp::app
