#include "firmware/estimation/estimator.hpp"

#include <algorithm>
#include <cmath>

namespace dp::estimation {

namespace {
// Full observer gain for this long after dead reckoning or a re-acquisition: about six position
// time constants of the 1.1 rad/s injection at the 0.2 slow-fix scale (1 / (1.1 * 0.2) = 4.5 s),
// so the estimate has caught up with the references before the scale returns (design choice;
// measured: one dead-reckoning entry for a 60 s loss, tests/unit/estimation_plant).
constexpr TimeNs kFullGainAfterRecovery_ns = 30 * kNsPerS;
}  // namespace

Status Estimator::init(const EstimatorConfig& cfg) noexcept {
  Estimator fresh;
  if (!ok(fresh.frame_.init(cfg.origin_lat_rad, cfg.origin_lon_rad)) ||
      !ok(fresh.observer_.init(cfg.observer)) || !ok(fresh.memory_.init(cfg.memory)) ||
      !ok(fresh.wind_.init(cfg.wind)) ||
      !ok(fresh.positions_.init(cfg.position_count, cfg.position)) ||
      !ok(fresh.headings_.init(cfg.heading_count, cfg.heading)) ||
      cfg.memory.period_s != cfg.observer.period_s ||
      !(cfg.position_hold_s >= 0.0 && cfg.position_hold_s <= 60.0) ||
      !(cfg.wind_feedforward_time_constant_s >= 0.0 &&
        cfg.wind_feedforward_time_constant_s <= 600.0) ||
      !(cfg.slow_fix_gain_exponent >= 0.0 && cfg.slow_fix_gain_exponent <= 1.0)) {
    return Status::kInvalidArgument;
  }
  for (std::size_t k = 0; k < cfg.position_count; ++k) {
    if (!cfg.lever_arm_m[k].allFinite() || cfg.lever_arm_m[k].norm() > 200.0) {
      return Status::kInvalidArgument;
    }
  }
  *this = fresh;
  cfg_ = cfg;
  initialised_ = true;
  return Status::kOk;
}

Status Estimator::step(const EstimatorInput& in, EstimatorOutput& out) noexcept {
  if (!initialised_) {
    return Status::kNotInitialised;
  }
  const double h = cfg_.observer.period_s;
  Vector3 thrust = in.thrust;
  if (!thrust.allFinite()) {
    counters_.rejected_inputs.increment();
    thrust.setZero();
  }
  double roll = 0.0;
  double pitch = 0.0;
  if (in.attitude_valid) {
    if (std::isfinite(in.roll_rad) && std::isfinite(in.pitch_rad)) {
      roll = in.roll_rad;
      pitch = in.pitch_rad;
    } else {
      counters_.rejected_inputs.increment();
    }
  }
  const bool rot_ok = in.rate_of_turn_valid && std::isfinite(in.rate_of_turn_rad_s);
  if (in.rate_of_turn_valid && !rot_ok) {
    counters_.rejected_inputs.increment();
  }

  // Headings.
  std::array<ReferenceSample, kMaxReferences> hs{};
  std::size_t first_fresh_h = kMaxReferences;
  for (std::size_t k = 0; k < cfg_.heading_count; ++k) {
    const HeadingMeasurement& m = in.heading[k];
    hs[k].fresh = m.fresh;
    hs[k].stamp_ns = m.stamp_ns;
    hs[k].value = Vector2{wrap_to_pi(m.heading_rad), 0.0};
    hs[k].raw = Vector2{m.heading_rad, 0.0};
    if (m.fresh && first_fresh_h == kMaxReferences && std::isfinite(m.heading_rad)) {
      first_fresh_h = k;
    }
  }
  Vector2 h_pred{observer_.predicted_measurement().z(), 0.0};
  if (!started_ && first_fresh_h < kMaxReferences) {
    h_pred = hs[first_fresh_h].value;  // bootstrap: no prediction yet
  }
  Vector2 h_fused = Vector2::Zero();
  double h_var = 0.0;
  const bool heading_ok = headings_.update(in.now_ns, hs, h_pred, h_fused, h_var);
  double psi_meas = observer_.state().eta.z();
  bool heading_measured = false;
  if (heading_ok) {
    psi_meas = h_fused.x();
    dr_heading_rad_ = psi_meas;
    heading_measured = true;
    have_heading_ = true;
    heading_dr_ = false;
  } else if (have_heading_) {
    bool all_lost = true;
    for (std::size_t k = 0; k < cfg_.heading_count; ++k) {
      all_lost = all_lost && headings_.alarm(k);
    }
    if (all_lost && !heading_dr_) {
      counters_.heading_lost_entries.increment();
    }
    heading_dr_ = all_lost;
    if (rot_ok) {
      dr_heading_rad_ = wrap_to_pi(dr_heading_rad_ + in.rate_of_turn_rad_s * h);
      psi_meas = dr_heading_rad_;
      heading_measured = true;  // rate-of-turn dead reckoning feeds the observer's heading
    }
  }

  // Positions (CO, NED).
  std::array<ReferenceSample, kMaxReferences> ps{};
  std::size_t first_fresh_p = kMaxReferences;
  bool any_fresh_p = false;
  for (std::size_t k = 0; k < cfg_.position_count; ++k) {
    const PositionFix& f = in.position[k];
    any_fresh_p = any_fresh_p || f.fresh;
    ps[k].fresh = f.fresh;
    ps[k].stamp_ns = f.stamp_ns;
    ps[k].raw = Vector2{f.lat_rad, f.lon_rad};
    if (f.fresh && std::isfinite(f.lat_rad) && std::isfinite(f.lon_rad)) {
      const Vector2 ant = frame_.to_ned(f.lat_rad, f.lon_rad);
      ps[k].value = lever_arm_correct(ant, cfg_.lever_arm_m[k], roll, pitch, psi_meas);
      if (first_fresh_p == kMaxReferences) {
        first_fresh_p = k;
      }
    } else {
      ps[k].value = Vector2::Constant(std::nan(""));
    }
  }
  const Vector3 y_pred = observer_.predicted_measurement();
  Vector2 p_pred = y_pred.head<2>();
  if (!started_ && first_fresh_p < kMaxReferences) {
    p_pred = ps[first_fresh_p].value;
  }
  Vector2 p_fused = Vector2::Zero();
  double p_var = 0.0;
  const bool position_ok = positions_.update(in.now_ns, ps, p_pred, p_fused, p_var);
  if (position_ok) {
    have_position_ = true;
  }
  bool all_pos_lost = true;
  for (std::size_t k = 0; k < cfg_.position_count; ++k) {
    all_pos_lost = all_pos_lost && positions_.alarm(k);
  }
  const bool dr = started_ && !position_ok && all_pos_lost;
  if (dr && !dead_reckoning_) {
    counters_.dead_reckoning_entries.increment();
  }
  const std::uint64_t reacquired = positions_.counters().reacquired.value();
  if ((dead_reckoning_ && !dr) || reacquired != reacquired_seen_) {
    full_gain_until_ns_ = in.now_ns + kFullGainAfterRecovery_ns;
    reacquired_seen_ = reacquired;
  }
  dead_reckoning_ = dr;

  // Start on the first position and heading.
  if (!started_) {
    if (position_ok && heading_ok) {
      observer_.reset(Vector3{p_fused.x(), p_fused.y(), psi_meas}, Vector3::Zero());
      memory_.reset();
      started_ = true;
    } else {
      out = EstimatorOutput{};
      for (std::size_t k = 0; k < kMaxReferences; ++k) {
        out.position_alarm[k] = k < cfg_.position_count && positions_.alarm(k);
        out.heading_alarm[k] = k < cfg_.heading_count && headings_.alarm(k);
      }
      return Status::kOk;
    }
  }

  // Feed-forward and observer.
  Vector3 tau_wind = Vector3::Zero();
  if (in.wind_valid) {
    if (std::isfinite(in.wind_speed_m_s) && std::isfinite(in.wind_angle_rad)) {
      tau_wind = wind_.force(in.wind_speed_m_s, in.wind_angle_rad);
    } else {
      counters_.rejected_inputs.increment();
    }
  }
  Vector3 tau_ff = tau_wind;
  if (cfg_.use_memory_in_observer) {
    tau_ff -= mu_hat_;
  }
  // Position injection: the fix, or between fixes the last fix held (zero-order hold) until the
  // next one is due.
  Vector2 p_meas = p_fused;
  bool p_injected = position_ok;
  bool p_held = false;
  if (position_ok) {
    // Fix interval: from the previous fix, clamped to [h, hold limit].
    const double interval_s =
        have_fix_ ? static_cast<double>(in.now_ns - last_fix_ns_) / static_cast<double>(kNsPerS)
                  : h;
    fix_interval_s_ = std::clamp(interval_s, h, std::max(h, cfg_.position_hold_s));
    last_fix_ = p_fused;
    last_fix_ns_ = in.now_ns;
    have_fix_ = true;
    hold_valid_ = true;
  } else if (any_fresh_p) {
    hold_valid_ = false;  // fresh fixes were all rejected: the last accepted one is stale
  } else if (hold_valid_) {
    // Held for one fix interval only, so a missing fix is not replaced by an old one.
    const double age_s =
        static_cast<double>(in.now_ns - last_fix_ns_) / static_cast<double>(kNsPerS);
    if (age_s < fix_interval_s_ - 0.5 * h) {
      p_meas = last_fix_;
      p_injected = true;
      p_held = true;
    } else {
      hold_valid_ = false;
    }
  }
  const Vector3 y{p_meas.x(), p_meas.y(), psi_meas};
  const std::array<bool, 3> measured{p_injected, p_injected, heading_measured};
  // A slow reference (fix interval > period) injects with less gain (slow_fix_gain_exponent).
  const double slow =
      cfg_.slow_fix_gain_exponent > 0.0 && fix_interval_s_ > h && in.now_ns >= full_gain_until_ns_
          ? std::pow(h / fix_interval_s_, cfg_.slow_fix_gain_exponent)
          : 1.0;
  observer_.step(y, measured, psi_meas, thrust, tau_ff, Vector3{slow, slow, 1.0});
  const ObserverState& s = observer_.state();
  mu_hat_ = memory_.step(s.nu);

  out.eta = s.eta;
  out.nu = s.nu;
  out.wave_motion = s.xi2;
  out.bias_ned = s.bias;
  out.bias_body = rotation_ned_from_body(s.eta.z()).transpose() * s.bias;
  out.mu_hat = mu_hat_;
  // The anemometer's noise and the turbulence above the vessel's bandwidth would go straight
  // into the thrust through eq. (49); the controller gets the wind force low-passed.
  const double tc = cfg_.wind_feedforward_time_constant_s;
  if (!wind_ff_started_ && in.wind_valid) {
    wind_ff_ = tau_wind;  // the first wind sample, not a ramp from zero
    wind_ff_started_ = true;
  }
  wind_ff_ += (tc > 0.0 ? h / (tc + h) : 1.0) * (tau_wind - wind_ff_);
  out.tau_wind = wind_ff_;
  out.tau_env = wind_ff_ + out.bias_body;
  out.valid = true;
  out.position_measured = position_ok;
  out.position_held = p_held;
  out.dead_reckoning = dead_reckoning_;
  out.heading_dead_reckoning = heading_dr_;
  for (std::size_t k = 0; k < kMaxReferences; ++k) {
    out.position_alarm[k] = k < cfg_.position_count && positions_.alarm(k);
    out.heading_alarm[k] = k < cfg_.heading_count && headings_.alarm(k);
  }
  return Status::kOk;
}

}  // namespace dp::estimation
