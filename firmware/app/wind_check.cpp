#include "firmware/app/wind_check.hpp"

#include <cmath>

namespace dp::app {

Status WindCheck::init(const WindCheckConfig& cfg) noexcept {
  if (!std::isfinite(cfg.max_step_m_s) || !(cfg.max_step_m_s > 0.0) ||
      cfg.max_rejected_in_row < 1U || cfg.freeze_samples < 2U || cfg.fault_hold_ns < 0) {
    return Status::kInvalidArgument;
  }
  *this = WindCheck{};  // state back to start, counters included (init is start-up only)
  cfg_ = cfg;
  return Status::kOk;
}

void WindCheck::on_sample(const WindSample& s, TimeNs now_ns) noexcept {
  // Freeze: bit-identical to the previous sample.
  const bool same = have_last_ && s.speed_m_s == last_.speed_m_s &&
                    s.angle_rad == last_.angle_rad && s.reference == last_.reference;
  repeats_ = same ? repeats_ + 1U : 1U;
  last_ = s;
  have_last_ = true;
  if (repeats_ >= cfg_.freeze_samples) {
    if (!frozen_) {
      counters_.freezes.increment();
    }
    frozen_ = true;
    last_hit_ns_ = now_ns;
    return;
  }
  frozen_ = false;
  // Spike: a step against the last accepted sample.
  if (have_accepted_ && std::fabs(s.speed_m_s - accepted_.speed_m_s) > cfg_.max_step_m_s) {
    ++rejected_in_row_;
    last_hit_ns_ = now_ns;
    if (rejected_in_row_ < cfg_.max_rejected_in_row) {
      counters_.spikes_rejected.increment();
      return;
    }
    counters_.reseeds.increment();  // the new level persisted: accept it, stay in fault
  }
  rejected_in_row_ = 0U;
  accepted_ = s;
  have_accepted_ = true;
}

bool WindCheck::fault(TimeNs now_ns) const noexcept {
  return frozen_ || (last_hit_ns_ >= 0 && now_ns - last_hit_ns_ <= cfg_.fault_hold_ns);
}

}  // namespace dp::app
