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
  bool follow_ok =
      cfg.datum_follow_m == 0.0 || (cfg.datum_follow_m >= 100.0 && cfg.datum_follow_m <= 2000.0);
  for (std::size_t k = 0; k < cfg.position_count && k < kMaxReferences; ++k) {
    follow_ok = follow_ok && 2.0 * cfg.datum_follow_m < cfg.position[k].range;
  }
  if (!follow_ok ||
      !ok(fresh.frame_.init(to_datum_grid(cfg.origin_lat_rad),
                            to_datum_grid(cfg.origin_lon_rad))) ||
      !ok(fresh.observer_.init(cfg.observer)) || !ok(fresh.memory_.init(cfg.memory)) ||
      !ok(fresh.wind_.init(cfg.wind)) ||
      !ok(fresh.positions_.init(cfg.position_count, cfg.position)) ||
      !ok(fresh.headings_.init(cfg.heading_count, cfg.heading)) ||
      cfg.memory.period_s != cfg.observer.period_s ||
      !(cfg.position_hold_s >= 0.0 && cfg.position_hold_s <= 60.0) ||
      !(cfg.wind_feedforward_time_constant_s >= 0.0 &&
        cfg.wind_feedforward_time_constant_s <= 600.0) ||
      !(cfg.slow_fix_gain_exponent >= 0.0 && cfg.slow_fix_gain_exponent <= 1.0) ||
      !(cfg.heading_kinematics_time_constant_s == 0.0 ||
        (cfg.heading_kinematics_time_constant_s >= 2.0 * cfg.observer.period_s &&
         cfg.heading_kinematics_time_constant_s <= 600.0)) ||
      !(cfg.heading_kinematics_damping >= 0.3 && cfg.heading_kinematics_damping <= 2.0) ||
      !(cfg.fix_quality.max_hdop >= 0.0 && cfg.fix_quality.max_hdop <= 100.0) ||
      !(cfg.fix_quality.nominal_hdop == 0.0 ||
        (cfg.fix_quality.nominal_hdop >= 0.5 &&
         (cfg.fix_quality.max_hdop == 0.0 ||
          cfg.fix_quality.nominal_hdop <= cfg.fix_quality.max_hdop))) ||
      cfg.fix_quality.accepted_methods == 0U) {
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

Estimator::CheckedInputs Estimator::check_inputs(const EstimatorInput& in) noexcept {
  CheckedInputs c{};
  c.thrust = in.thrust;
  if (!c.thrust.allFinite()) {
    counters_.rejected_inputs.increment();
    c.thrust.setZero();
  }
  if (in.attitude_valid) {
    if (std::isfinite(in.roll_rad) && std::isfinite(in.pitch_rad)) {
      c.roll_rad = in.roll_rad;
      c.pitch_rad = in.pitch_rad;
      c.attitude_ok = true;
    } else {
      counters_.rejected_inputs.increment();
    }
  }
  c.rate_of_turn_ok = in.rate_of_turn_valid && std::isfinite(in.rate_of_turn_rad_s);
  if (in.rate_of_turn_valid && !c.rate_of_turn_ok) {
    counters_.rejected_inputs.increment();
  }
  return c;
}

Status Estimator::set_datum(double lat_rad, double lon_rad) noexcept {
  if (!initialised_) {
    return Status::kNotInitialised;
  }
  return move_datum(lat_rad, lon_rad) ? Status::kOk : Status::kInvalidArgument;
}

bool Estimator::move_datum(double lat_rad, double lon_rad) noexcept {
  LocalFrame moved{};
  if (!std::isfinite(lat_rad) || !std::isfinite(lon_rad) ||
      !ok(moved.init(to_datum_grid(lat_rad), to_datum_grid(wrap_to_pi(lon_rad))))) {
    return false;  // beyond +-89 deg: the datum stays (the frame is not defined there)
  }
  if (moved.lat0_rad() == frame_.lat0_rad() && moved.lon0_rad() == frame_.lon0_rad()) {
    return true;  // already there (a restart's persisted datum equal to the package's)
  }
  // The new origin in the old frame: every held position moves by it. Both frames are linear
  // in latitude/longitude; their scales differ by (cos lat1 / cos lat0 - 1) <= 3e-4 for a
  // 2 km move at 60 deg, so positions near the ship (the only ones held) move exactly enough.
  const Vector2 origin = frame_.to_ned(moved.lat0_rad(), moved.lon0_rad());
  observer_.move_origin(origin);
  positions_.move_origin(origin);
  last_fix_ -= origin;
  frame_ = moved;
  counters_.datum_moves.increment();
  return true;
}

void Estimator::follow_datum(const EstimatorInput& in) noexcept {
  if (cfg_.datum_follow_m <= 0.0 || in.datum_locked) {
    return;
  }
  double lat = 0.0;
  double lon = 0.0;
  if (started_) {
    const Vector2 p = observer_.state().eta.head<2>();
    if (p.norm() <= cfg_.datum_follow_m) {
      return;
    }
    frame_.to_geodetic(p, lat, lon);
  } else {
    // Before the start: the first fix far from the datum (it would fail the range test).
    const PositionFix* first = nullptr;
    for (std::size_t k = 0; k < cfg_.position_count && first == nullptr; ++k) {
      const PositionFix& f = in.position[k];
      if (f.fresh && std::isfinite(f.lat_rad) && std::isfinite(f.lon_rad)) {
        first = &f;
      }
    }
    if (first == nullptr ||
        frame_.to_ned(first->lat_rad, first->lon_rad).norm() <= cfg_.datum_follow_m) {
      return;
    }
    lat = first->lat_rad;
    lon = first->lon_rad;
  }
  (void)move_datum(lat, lon);  // near a pole: the datum stays, and the range test refuses
}

Estimator::HeadingFix Estimator::fuse_headings(const EstimatorInput& in, const CheckedInputs& c,
                                               double h) noexcept {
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
  HeadingFix out{};
  out.fused = headings_.update(in.now_ns, hs, h_pred, h_fused, h_var);
  out.heading_rad = observer_.state().eta.z();
  if (out.fused) {
    out.heading_rad = h_fused.x();
    dr_heading_rad_ = out.heading_rad;
    out.measured = true;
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
    if (c.rate_of_turn_ok) {
      dr_heading_rad_ = wrap_to_pi(dr_heading_rad_ + in.rate_of_turn_rad_s * h);
      out.heading_rad = dr_heading_rad_;
      out.measured = true;  // rate-of-turn dead reckoning feeds the observer's heading
    }
  }
  return out;
}

bool Estimator::fix_quality_ok(const PositionFix& f) const noexcept {
  if (!f.quality_known) {
    return true;
  }
  const FixQualityConfig& q = cfg_.fix_quality;
  const bool method_ok = f.method < 16U && (q.accepted_methods & (1U << f.method)) != 0U;
  const bool hdop_ok = q.max_hdop <= 0.0 || !f.hdop_valid || f.hdop <= q.max_hdop;
  return method_ok && hdop_ok && !f.late;
}

double Estimator::fix_sigma_scale(const PositionFix& f) const noexcept {
  const double nominal = cfg_.fix_quality.nominal_hdop;
  if (!f.quality_known || !f.hdop_valid || nominal <= 0.0 || !(f.hdop > nominal)) {
    return 1.0;
  }
  return f.hdop / nominal;
}

Estimator::PositionFixes Estimator::fuse_positions(const EstimatorInput& in, const CheckedInputs& c,
                                                   const HeadingFix& heading) noexcept {
  std::array<ReferenceSample, kMaxReferences> ps{};
  std::size_t first_fresh_p = kMaxReferences;
  PositionFixes out{};
  for (std::size_t k = 0; k < cfg_.position_count; ++k) {
    const PositionFix& f = in.position[k];
    out.any_fresh = out.any_fresh || f.fresh;
    ps[k].fresh = f.fresh;
    ps[k].stamp_ns = f.stamp_ns;
    ps[k].raw = Vector2{f.lat_rad, f.lon_rad};
    ps[k].quality_ok = fix_quality_ok(f);
    ps[k].sigma_scale = fix_sigma_scale(f);
    if (f.fresh && std::isfinite(f.lat_rad) && std::isfinite(f.lon_rad)) {
      const Vector2 ant = frame_.to_ned(f.lat_rad, f.lon_rad);
      ps[k].value =
          lever_arm_correct(ant, cfg_.lever_arm_m[k], c.roll_rad, c.pitch_rad, heading.heading_rad);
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
  double p_var = 0.0;
  out.fused_ok = positions_.update(in.now_ns, ps, p_pred, out.fused, p_var);
  if (out.fused_ok) {
    have_position_ = true;
    out.information_ratio = positions_.information_ratio();
  }
  bool all_pos_lost = true;
  for (std::size_t k = 0; k < cfg_.position_count; ++k) {
    all_pos_lost = all_pos_lost && positions_.alarm(k);
  }
  const bool dr = started_ && !out.fused_ok && all_pos_lost;
  if (dr && !dead_reckoning_) {
    counters_.dead_reckoning_entries.increment();
  }
  const std::uint64_t reacquired = positions_.counters().reacquired.value();
  if ((dead_reckoning_ && !dr) || reacquired != reacquired_seen_) {
    full_gain_until_ns_ = in.now_ns + kFullGainAfterRecovery_ns;
    reacquired_seen_ = reacquired;
  }
  dead_reckoning_ = dr;
  return out;
}

bool Estimator::start(const PositionFixes& p, const HeadingFix& heading) noexcept {
  // Start on the first position and heading.
  if (!started_ && p.fused_ok && heading.fused) {
    observer_.reset(Vector3{p.fused.x(), p.fused.y(), heading.heading_rad}, Vector3::Zero());
    memory_.reset();
    started_ = true;
  }
  return started_;
}

Vector3 Estimator::wind_force(const EstimatorInput& in) noexcept {
  if (!in.wind_valid) {
    return Vector3::Zero();
  }
  if (std::isfinite(in.wind_speed_m_s) && std::isfinite(in.wind_angle_rad)) {
    return wind_.force(in.wind_speed_m_s, in.wind_angle_rad);
  }
  counters_.rejected_inputs.increment();
  return Vector3::Zero();
}

Estimator::Injection Estimator::injection(const PositionFixes& p, const HeadingFix& heading,
                                          TimeNs now_ns, double h) noexcept {
  // Position injection: the fix, or between fixes the last fix held (zero-order hold) until the
  // next one is due.
  Vector2 p_meas = p.fused;
  bool p_injected = p.fused_ok;
  Injection out{};
  if (p.fused_ok) {
    // Fix interval: from the previous fix, clamped to [h, hold limit].
    const double interval_s =
        have_fix_ ? static_cast<double>(now_ns - last_fix_ns_) / static_cast<double>(kNsPerS) : h;
    fix_interval_s_ = std::clamp(interval_s, h, std::max(h, cfg_.position_hold_s));
    last_fix_ = p.fused;
    last_fix_ns_ = now_ns;
    last_fix_information_ = p.information_ratio;
    have_fix_ = true;
    hold_valid_ = true;
  } else if (p.any_fresh) {
    hold_valid_ = false;  // fresh fixes were all rejected: the last accepted one is stale
  } else if (hold_valid_) {
    // Held for one fix interval only, so a missing fix is not replaced by an old one.
    const double age_s = static_cast<double>(now_ns - last_fix_ns_) / static_cast<double>(kNsPerS);
    if (age_s < fix_interval_s_ - 0.5 * h) {
      p_meas = last_fix_;
      p_injected = true;
      out.position_held = true;
    } else {
      hold_valid_ = false;
    }
  }
  out.y = Vector3{p_meas.x(), p_meas.y(), heading.heading_rad};
  out.measured = {p_injected, p_injected, heading.measured};
  // A slow reference (fix interval > period) injects with less gain (slow_fix_gain_exponent);
  // a fix whose receivers state less accuracy than nominal (HDOP) with its information ratio.
  out.position_gain_scale =
      cfg_.slow_fix_gain_exponent > 0.0 && fix_interval_s_ > h && now_ns >= full_gain_until_ns_
          ? std::pow(h / fix_interval_s_, cfg_.slow_fix_gain_exponent)
          : 1.0;
  if (last_fix_information_ < 1.0) {
    out.position_gain_scale *= last_fix_information_;
  }
  return out;
}

void Estimator::write_alarms(EstimatorOutput& out) const noexcept {
  for (std::size_t k = 0; k < kMaxReferences; ++k) {
    out.position_alarm[k] = k < cfg_.position_count && positions_.alarm(k);
    out.heading_alarm[k] = k < cfg_.heading_count && headings_.alarm(k);
  }
}

Vector3 Estimator::heading_kinematics_load(const CheckedInputs& c, double h) noexcept {
  const double tc = cfg_.heading_kinematics_time_constant_s;
  if (tc <= 0.0) {
    return Vector3::Zero();
  }
  // psi_dot - r, rad/s; zero without an attitude (decays through the filter). The pitch rate is
  // differenced per period: an MRU slower than the control rate gives steps, which the filter
  // smooths.
  double delta = 0.0;
  if (c.attitude_ok) {
    if (have_pitch_) {
      const double pitch_rate = (c.pitch_rad - last_pitch_rad_) / h;
      delta = pitch_rate * std::tan(c.roll_rad) / std::cos(c.pitch_rad);
    }
    last_pitch_rad_ = c.pitch_rad;
    have_pitch_ = true;
  } else {
    have_pitch_ = false;
  }
  // x'' = wn^2 (delta - x) - 2 zeta wn x', semi-implicit Euler (wn h <= 0.5 by init()).
  const double wn = 1.0 / tc;
  kin_v_ += h * (wn * wn * (delta - kin_x_) - 2.0 * cfg_.heading_kinematics_damping * wn * kin_v_);
  kin_x_ += h * kin_v_;
  return cfg_.observer.mass.col(2) * kin_v_ + cfg_.observer.damping.col(2) * kin_x_;
}

void Estimator::catch_up(TimeNs now_ns, double h, const Vector3& thrust,
                         const Vector3& tau_ff) noexcept {
  const TimeNs period_ns = static_cast<TimeNs>(std::llround(h * 1e9));
  if (have_last_step_ && period_ns > 0 && now_ns - last_step_ns_ > period_ns + period_ns / 2) {
    // Whole periods between the previous step and this one (this step covers the last one).
    TimeNs n = (now_ns - last_step_ns_ + period_ns / 2) / period_ns - 1;
    if (n > kMaxCatchUpPeriods) {
      counters_.catch_up_capped.increment();
      n = kMaxCatchUpPeriods;
    }
    constexpr std::array<bool, 3> kNone{false, false, false};
    for (TimeNs k = 0; k < n; ++k) {
      const ObserverState& s = observer_.state();
      observer_.step(s.eta + s.xi2, kNone, s.eta.z(), thrust, tau_ff);
      mu_hat_ = memory_.step(observer_.state().nu);
      counters_.catch_up_periods.increment();
    }
  }
  last_step_ns_ = now_ns;
  have_last_step_ = true;
}

Status Estimator::step(const EstimatorInput& in, EstimatorOutput& out) noexcept {
  if (!initialised_) {
    return Status::kNotInitialised;
  }
  const double h = cfg_.observer.period_s;
  const CheckedInputs checked = check_inputs(in);
  follow_datum(in);
  const HeadingFix heading = fuse_headings(in, checked, h);
  const PositionFixes position = fuse_positions(in, checked, heading);
  if (!start(position, heading)) {
    out = EstimatorOutput{};
    write_alarms(out);
    return Status::kOk;
  }

  // Feed-forward and observer.
  const Vector3 tau_wind = wind_force(in);
  const Vector3 tau_kin = heading_kinematics_load(checked, h);
  Vector3 tau_ff = tau_wind + tau_kin;
  if (cfg_.use_memory_in_observer) {
    tau_ff -= mu_hat_;
  }
  catch_up(in.now_ns, h, checked.thrust, tau_ff);
  const Injection inj = injection(position, heading, in.now_ns, h);
  const double slow = inj.position_gain_scale;
  observer_.step(inj.y, inj.measured, heading.heading_rad, checked.thrust, tau_ff,
                 Vector3{slow, slow, 1.0});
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
  out.tau_kinematics = tau_kin;
  out.tau_env = wind_ff_ + out.bias_body + tau_kin;
  out.valid = true;
  out.position_measured = position.fused_ok;
  out.position_held = inj.position_held;
  out.dead_reckoning = dead_reckoning_;
  out.heading_dead_reckoning = heading_dr_;
  write_alarms(out);
  return Status::kOk;
}

}  // namespace dp::estimation
