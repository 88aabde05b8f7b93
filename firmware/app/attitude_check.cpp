#include "firmware/app/attitude_check.hpp"

#include <cmath>

namespace dp::app {

Status AttitudeCheck::init(const AttitudeCheckConfig& cfg) noexcept {
  if (!std::isfinite(cfg.max_rate_rad_s) || !(cfg.max_rate_rad_s > 0.0) ||
      !std::isfinite(cfg.margin_rad) || cfg.margin_rad < 0.0 || cfg.max_rejected_in_row < 1U ||
      cfg.fault_hold_ns < 0) {
    return Status::kInvalidArgument;
  }
  *this = AttitudeCheck{};  // start-up only: state and counters from zero
  cfg_ = cfg;
  return Status::kOk;
}

void AttitudeCheck::on_sample(const AttitudeSample& s, TimeNs received_ns) noexcept {
  if (accepted_ns_ >= 0) {
    const double dt_s = static_cast<double>(received_ns - accepted_ns_) * 1e-9;
    const double bound = cfg_.margin_rad + cfg_.max_rate_rad_s * (dt_s > 0.0 ? dt_s : 0.0);
    const bool spike = std::fabs(s.roll_rad - accepted_.roll_rad) > bound ||
                       std::fabs(s.pitch_rad - accepted_.pitch_rad) > bound;
    if (spike) {
      last_hit_ns_ = received_ns;
      ++rejected_in_row_;
      if (rejected_in_row_ < cfg_.max_rejected_in_row) {
        counters_.spikes_rejected.increment();
        return;
      }
      counters_.reseeds.increment();  // the new level persisted: accept it
    }
  }
  rejected_in_row_ = 0U;
  accepted_ = s;
  accepted_ns_ = received_ns;
}

bool AttitudeCheck::fault(TimeNs now_ns) const noexcept {
  return last_hit_ns_ >= 0 && now_ns - last_hit_ns_ <= cfg_.fault_hold_ns;
}

}  // namespace dp::app
