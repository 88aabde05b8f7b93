#include "firmware/allocation/allocator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dp::allocation {
namespace {

/// Largest angle step one local-frame solve may take (the tangential box uses tan()).
constexpr double kMaxWindowRad = kPi / 3.0;
/// Steady-state refinement schedule of the azimuth angles (consequence analysis): coarse steps
/// find the best direction (up to 180 deg away), fine steps remove the box-corner loss.
constexpr std::array<double, ThrustAllocator::kConsequenceSolves> kSteadySteps{
    kPi / 3.0, kPi / 3.0, kPi / 3.0, kPi / 18.0, kPi / 60.0, kPi / 180.0};
constexpr double kTinyThrust = 1.0e-9;  ///< normalised; below it an azimuth keeps its angle
/// Below this share of its rating an azimuth idles: its angle is no start for a consequence case.
constexpr double kIdleThrustRatio = 0.01;

bool finite(double v) noexcept {
  return std::isfinite(v);
}

bool in_sector(const ForbiddenSector& s, double angle_rad) noexcept {
  const double width = wrap_to_two_pi(s.end_rad - s.start_rad);
  return wrap_to_two_pi(angle_rad - s.start_rad) <= width;
}

bool valid_thruster(const ThrusterConfig& t) noexcept {
  const bool finite_all = finite(t.x_m) && finite(t.y_m) && finite(t.direction_rad) &&
                          finite(t.min_thrust_N) && finite(t.max_thrust_N) &&
                          finite(t.rate_N_per_s) && finite(t.slew_rad_per_s) &&
                          finite(t.rated_power_W);
  if (!finite_all || t.max_thrust_N <= 0.0 || t.min_thrust_N > 0.0 || t.rate_N_per_s <= 0.0 ||
      t.rated_power_W <= 0.0 || t.sector_count > kMaxSectors) {
    return false;
  }
  if (t.type == ThrusterType::kAzimuth) {
    if (t.min_thrust_N != 0.0 || t.slew_rad_per_s <= 0.0) {
      return false;
    }
    for (std::size_t k = 0; k < t.sector_count; ++k) {
      const ForbiddenSector& s = t.sectors[k];
      if (!finite(s.start_rad) || !finite(s.end_rad) || std::fabs(s.start_rad) > kTwoPi ||
          std::fabs(s.end_rad) > kTwoPi || wrap_to_two_pi(s.end_rad - s.start_rad) >= kPi ||
          in_sector(s, t.direction_rad)) {
        return false;
      }
    }
  } else if (t.sector_count != 0) {
    return false;
  }
  return true;
}

}  // namespace

Status ThrustAllocator::init(const AllocatorConfig& config) noexcept {
  if (config.thruster_count == 0 || config.thruster_count > kMaxThrusters ||
      !finite(config.period_s) || config.period_s <= 0.0 || !config.normalisation.allFinite() ||
      (config.normalisation.array() <= 0.0).any() || !config.residual_eps.allFinite() ||
      (config.residual_eps.array() <= 0.0).any() || config.max_iterations < 1 ||
      config.max_iterations > 1000 || !finite(config.attainable_relative_residual) ||
      config.attainable_relative_residual <= 0.0 || !finite(config.consequence_relative_residual) ||
      config.consequence_relative_residual <= 0.0 || !finite(config.consequence_period_s) ||
      config.consequence_period_s < config.period_s || !finite(config.azimuth_hold_ratio) ||
      config.azimuth_hold_ratio < 0.0 || config.azimuth_hold_ratio >= 1.0 ||
      !finite(config.azimuth_hold_power_margin) || config.azimuth_hold_power_margin < 0.0) {
    return Status::kInvalidArgument;
  }
  double p_ref = 0.0;
  for (std::size_t i = 0; i < config.thruster_count; ++i) {
    if (!valid_thruster(config.thrusters[i]) || config.thrusters[i].failure_group > kMaxThrusters) {
      return Status::kInvalidArgument;
    }
    p_ref = std::max(p_ref, config.thrusters[i].rated_power_W);
  }
  config_ = config;
  count_ = config.thruster_count;
  std::size_t var = 0;
  for (std::size_t i = 0; i < count_; ++i) {
    const ThrusterConfig& t = config_.thrusters[i];
    layout_.first_var[i] = var;
    layout_.var_count[i] = (t.type == ThrusterType::kAzimuth) ? 2U : 1U;
    var += layout_.var_count[i];
    thrust_N_[i] = 0.0;
    angle_rad_[i] = wrap_to_pi(t.direction_rad);
    available_[i] = true;
    case_ok_[i] = true;
    weight_[i] = t.rated_power_W / p_ref;
  }
  const double cases =
      std::ceil(static_cast<double>(count_) * config_.period_s / config_.consequence_period_s);
  cases_per_step_ = std::clamp(static_cast<std::size_t>(cases), std::size_t{1}, count_);
  next_case_ = 0;
  cases_done_ = 0;
  sweep_complete_ = false;
  consequence_alarm_ = false;
  initialised_ = true;
  return Status::kOk;
}

Status ThrustAllocator::set_available(std::size_t index, bool available) noexcept {
  if (!initialised_) {
    return Status::kNotInitialised;
  }
  if (index >= count_) {
    return Status::kInvalidArgument;
  }
  if (available_[index] && !available) {
    counters_.thruster_removals.increment();
  }
  if (available_[index] != available) {
    // The layout changed: the consequence sweep starts again for the new set.
    cases_done_ = 0;
    sweep_complete_ = false;
  }
  available_[index] = available;
  return Status::kOk;
}

void ThrustAllocator::angle_window(std::size_t i, double angle_rad, double max_step_rad,
                                   double& dlo, double& dhi) const noexcept {
  const ThrusterConfig& t = config_.thrusters[i];
  const double step = std::min(max_step_rad, kMaxWindowRad);
  dlo = -step;
  dhi = step;
  // Stop just short of a sector edge (1e-9 rad) so that round-off cannot enter it.
  constexpr double kMargin = 1.0e-9;
  for (std::size_t k = 0; k < t.sector_count; ++k) {
    const ForbiddenSector& s = t.sectors[k];
    const double ahead = wrap_to_two_pi(s.start_rad - angle_rad);  // turning positive
    const double behind = wrap_to_two_pi(angle_rad - s.end_rad);   // turning negative
    if (ahead <= step) {
      dhi = std::min(dhi, std::max(0.0, ahead - kMargin));
    }
    if (behind <= step) {
      dlo = std::max(dlo, -std::max(0.0, behind - kMargin));
    }
  }
}

Vector3 ThrustAllocator::force_of(std::size_t i, double thrust_N, double angle_rad) const noexcept {
  const ThrusterConfig& t = config_.thrusters[i];
  const double c = std::cos(angle_rad);
  const double s = std::sin(angle_rad);
  return Vector3{thrust_N * c, thrust_N * s, thrust_N * (t.x_m * s - t.y_m * c)};
}

void ThrustAllocator::build(const Vector3& tau_scaled,
                            const std::array<double, kMaxThrusters>& angle_rad,
                            const std::array<double, kMaxThrusters>& thrust_prev_N,
                            const std::array<bool, kMaxThrusters>& use, bool per_period,
                            double steady_step_rad, PowerQpProblem& p,
                            std::array<double, kMaxThrusters>& dlo,
                            std::array<double, kMaxThrusters>& dhi) const noexcept {
  const Vector3 inv_norm = config_.normalisation.cwiseInverse();
  p.t = tau_scaled;
  p.eps = config_.residual_eps;
  p.n = 0;
  for (std::size_t i = 0; i < count_; ++i) {
    if (!use[i]) {
      continue;
    }
    const ThrusterConfig& t = config_.thrusters[i];
    const double tmax = t.max_thrust_N;
    double lo_N = t.min_thrust_N;
    double hi_N = t.max_thrust_N;
    if (per_period) {
      const double dT = t.rate_N_per_s * config_.period_s;
      lo_N = std::max(lo_N, thrust_prev_N[i] - dT);
      hi_N = std::min(hi_N, thrust_prev_N[i] + dT);
    }
    const double a = angle_rad[i];
    const double c = std::cos(a);
    const double s = std::sin(a);
    const auto col_r = static_cast<Eigen::Index>(p.n);
    p.b.col(col_r) = Vector3{c, s, t.x_m * s - t.y_m * c}.cwiseProduct(inv_norm) * tmax;
    p.w[p.n] = weight_[i];
    p.f0[p.n] = thrust_prev_N[i] / tmax;
    if (t.type != ThrusterType::kAzimuth) {
      p.lo[p.n] = lo_N / tmax;
      p.hi[p.n] = hi_N / tmax;
      ++p.n;
      continue;
    }
    const double max_step = per_period ? t.slew_rad_per_s * config_.period_s : steady_step_rad;
    angle_window(i, a, max_step, dlo[i], dhi[i]);
    const double dm = std::max(std::fabs(dlo[i]), std::fabs(dhi[i]));
    const double r_hi = (hi_N / tmax) * std::cos(dm);
    p.lo[p.n] = std::min(std::max(0.0, lo_N / tmax), r_hi);
    p.hi[p.n] = r_hi;
    ++p.n;
    p.b.col(static_cast<Eigen::Index>(p.n)) =
        Vector3{-s, c, t.x_m * c + t.y_m * s}.cwiseProduct(inv_norm) * tmax;
    p.w[p.n] = weight_[i];
    p.f0[p.n] = 0.0;
    p.lo[p.n] = r_hi * std::tan(dlo[i]);
    p.hi[p.n] = r_hi * std::tan(dhi[i]);
    ++p.n;
  }
}

Status ThrustAllocator::step(const Vector3& tau, AllocationOutput& out) noexcept {
  if (!initialised_) {
    return Status::kNotInitialised;
  }
  if (!tau.allFinite()) {
    counters_.rejected_demands.increment();
    return Status::kNotFinite;
  }
  // Failed/deselected thrusters stop now (no rate limit on an emergency stop) and leave the
  // problem in this same step.
  for (std::size_t i = 0; i < count_; ++i) {
    if (!available_[i]) {
      thrust_N_[i] = 0.0;
    }
  }
  const Vector3 tau_scaled = tau.cwiseQuotient(config_.normalisation);
  PowerQpProblem p;
  std::array<double, kMaxThrusters> dlo{};
  std::array<double, kMaxThrusters> dhi{};
  build(tau_scaled, angle_rad_, thrust_N_, available_, true, 0.0, p, dlo, dhi);
  PowerQpResult r = solve_power_qp(p, config_.max_iterations);
  if (!r.converged) {
    counters_.iteration_limit.increment();
  }
  hold_idle_azimuths(p, r, dlo, dhi);

  // Back to (thrust, angle), clamped to this period's limits.
  Vector3 achieved = Vector3::Zero();
  std::size_t v = 0;
  for (std::size_t i = 0; i < count_; ++i) {
    const ThrusterConfig& t = config_.thrusters[i];
    if (!available_[i]) {
      out.commands[i] = ThrusterForceCommand{0.0, angle_rad_[i]};
      continue;
    }
    const double dT = t.rate_N_per_s * config_.period_s;
    const double lo_N = std::max(t.min_thrust_N, thrust_N_[i] - dT);
    const double hi_N = std::min(t.max_thrust_N, thrust_N_[i] + dT);
    if (t.type != ThrusterType::kAzimuth) {
      thrust_N_[i] = std::clamp(r.f[v] * t.max_thrust_N, lo_N, hi_N);
      ++v;
    } else {
      const double ur = r.f[v];
      const double ut = r.f[v + 1];
      v += 2;
      double delta = 0.0;
      if (std::hypot(ur, ut) > kTinyThrust) {
        delta = std::clamp(std::atan2(ut, ur), dlo[i], dhi[i]);
      }
      const double along = (ur * std::cos(delta) + ut * std::sin(delta)) * t.max_thrust_N;
      thrust_N_[i] = std::clamp(along, std::max(0.0, lo_N), hi_N);
      angle_rad_[i] = wrap_to_pi(angle_rad_[i] + delta);
    }
    out.commands[i] = ThrusterForceCommand{thrust_N_[i], angle_rad_[i]};
    achieved += force_of(i, thrust_N_[i], angle_rad_[i]);
  }
  for (std::size_t i = count_; i < kMaxThrusters; ++i) {
    out.commands[i] = ThrusterForceCommand{};
  }
  const Vector3 res = (tau - achieved).cwiseQuotient(config_.normalisation);
  out.achieved = achieved;
  out.relative_residual = res.norm() / std::max(tau_scaled.norm(), 1.0e-9);
  out.attainable = out.relative_residual < config_.attainable_relative_residual;
  out.iterations = r.iterations;
  if (!out.attainable) {
    counters_.unattainable_steps.increment();
  }
  run_consequence(tau);
  return Status::kOk;
}

// A barely used azimuth turns after every small change of the demand (at 3-5 % of its rating
// the paper ship's bow azimuth turned 160-920 deg per 100 s in station keeping): its angle is
// atan2 of two small numbers. Such azimuths keep their angle: the period is solved again with
// their turn fixed, and the other units take what they gave, unless that leaves a larger
// residual (the held angle is needed: a demand the others cannot meet). O(n) plus one solve.
void ThrustAllocator::hold_idle_azimuths(PowerQpProblem& p, PowerQpResult& r,
                                         std::array<double, kMaxThrusters>& dlo,
                                         std::array<double, kMaxThrusters>& dhi) noexcept {
  if (config_.azimuth_hold_ratio <= 0.0) {
    return;
  }
  std::array<bool, kMaxThrusters> held{};
  bool any = false;
  std::size_t v = 0;
  for (std::size_t i = 0; i < count_; ++i) {
    if (!available_[i]) {
      continue;
    }
    if (config_.thrusters[i].type != ThrusterType::kAzimuth) {
      ++v;
      continue;
    }
    const bool turns = p.lo[v + 1U] != 0.0 || p.hi[v + 1U] != 0.0;
    if (turns && std::hypot(r.f[v], r.f[v + 1U]) < config_.azimuth_hold_ratio) {
      held[i] = true;
      any = true;
      p.lo[v + 1U] = 0.0;
      p.hi[v + 1U] = 0.0;
    }
    v += 2U;
  }
  if (!any) {
    return;
  }
  const PowerQpResult h = solve_power_qp(p, config_.max_iterations);
  auto residual = [&p](const PowerQpResult& q) {
    Vector3 s = -p.t;
    for (std::size_t k = 0; k < p.n; ++k) {
      s += p.b.col(static_cast<Eigen::Index>(k)) * q.f[k];
    }
    return s.norm();
  };
  auto power = [&p](const PowerQpResult& q) {
    double sum = 0.0;
    for (std::size_t k = 0; k < p.n; ++k) {
      sum += p.w[k] * q.f[k] * q.f[k];
    }
    return sum;
  };
  const double tolerance = config_.attainable_relative_residual * std::max(p.t.norm(), 1.0e-9);
  if (residual(h) > residual(r) + tolerance ||
      power(h) > power(r) * (1.0 + config_.azimuth_hold_power_margin)) {
    counters_.azimuth_hold_refused.increment();
    return;
  }
  if (!h.converged) {
    counters_.iteration_limit.increment();
  }
  r = h;
  for (std::size_t i = 0; i < count_; ++i) {
    if (held[i]) {
      dlo[i] = 0.0;
      dhi[i] = 0.0;
    }
  }
  counters_.azimuth_held_steps.increment();
}

Status ThrustAllocator::seed(std::size_t index, double thrust_N, double angle_rad) noexcept {
  if (!initialised_ || index >= count_ || !finite(thrust_N) || !finite(angle_rad)) {
    return Status::kInvalidArgument;
  }
  const ThrusterConfig& t = config_.thrusters[index];
  if (!available_[index]) {
    return Status::kOk;  // stopped: it restarts from zero
  }
  thrust_N_[index] = std::clamp(thrust_N, t.min_thrust_N, t.max_thrust_N);
  if (t.type == ThrusterType::kAzimuth) {
    const double a = wrap_to_pi(angle_rad);
    for (std::size_t k = 0; k < t.sector_count; ++k) {
      if (in_sector(t.sectors[k], a)) {
        return Status::kOk;
      }
    }
    angle_rad_[index] = a;
  }
  return Status::kOk;
}

double ThrustAllocator::steady_state_residual(const Vector3& tau,
                                              std::size_t excluded) const noexcept {
  std::array<bool, kMaxThrusters> out{};
  if (excluded < count_) {
    out[excluded] = true;
  }
  return steady_state(tau, out).relative_residual;
}

SteadyStateAllocation ThrustAllocator::steady_state(
    const Vector3& tau, const std::array<bool, kMaxThrusters>& excluded) const noexcept {
  return steady_state_from(tau, excluded, angle_rad_);
}

SteadyStateAllocation ThrustAllocator::steady_state_from(
    const Vector3& tau, const std::array<bool, kMaxThrusters>& excluded,
    const std::array<double, kMaxThrusters>& start_angle_rad) const noexcept {
  std::array<bool, kMaxThrusters> use = available_;
  std::array<double, kMaxThrusters> angle = angle_rad_;
  for (std::size_t i = 0; i < count_; ++i) {
    use[i] = use[i] && !excluded[i];
    if (config_.thrusters[i].type == ThrusterType::kAzimuth) {
      angle[i] = wrap_to_pi(start_angle_rad[i]);
    }
  }
  std::array<double, kMaxThrusters> thrust{};
  const Vector3 tau_scaled = tau.cwiseQuotient(config_.normalisation);
  Vector3 achieved = Vector3::Zero();
  PowerQpProblem p;
  std::array<double, kMaxThrusters> dlo{};
  std::array<double, kMaxThrusters> dhi{};
  for (const double step_rad : kSteadySteps) {
    build(tau_scaled, angle, thrust, use, false, step_rad, p, dlo, dhi);
    const PowerQpResult r = solve_power_qp(p, config_.max_iterations);
    achieved.setZero();
    std::size_t v = 0;
    for (std::size_t i = 0; i < count_; ++i) {
      if (!use[i]) {
        continue;
      }
      const ThrusterConfig& t = config_.thrusters[i];
      if (t.type != ThrusterType::kAzimuth) {
        thrust[i] = r.f[v] * t.max_thrust_N;
        ++v;
      } else {
        const double ur = r.f[v];
        const double ut = r.f[v + 1];
        v += 2;
        double delta = 0.0;
        if (std::hypot(ur, ut) > kTinyThrust) {
          delta = std::clamp(std::atan2(ut, ur), dlo[i], dhi[i]);
        }
        thrust[i] = std::clamp((ur * std::cos(delta) + ut * std::sin(delta)) * t.max_thrust_N, 0.0,
                               t.max_thrust_N);
        angle[i] = wrap_to_pi(angle[i] + delta);
      }
      achieved += force_of(i, thrust[i], angle[i]);
    }
  }
  SteadyStateAllocation s;
  for (std::size_t i = 0; i < count_; ++i) {
    s.commands[i].thrust_N = use[i] ? thrust[i] : 0.0;
    s.commands[i].direction_rad = config_.thrusters[i].type == ThrusterType::kAzimuth
                                      ? angle[i]
                                      : config_.thrusters[i].direction_rad;
  }
  s.achieved = achieved;
  const Vector3 res = (tau - achieved).cwiseQuotient(config_.normalisation);
  s.relative_residual = res.norm() / std::max(tau_scaled.norm(), 1.0e-9);
  return s;
}

void ThrustAllocator::run_consequence(const Vector3& tau) noexcept {
  for (std::size_t k = 0; k < cases_per_step_; ++k) {
    const std::size_t i = next_case_;
    next_case_ = (next_case_ + 1) % count_;
    if (!available_[i]) {
      case_ok_[i] = true;  // already lost: its failure adds nothing
    } else {
      // The worst case of unit i: it fails with every unit of its failure group.
      std::array<bool, kMaxThrusters> out{};
      const std::uint8_t g = config_.thrusters[i].failure_group;
      for (std::size_t j = 0; j < count_; ++j) {
        out[j] = j == i || (g != 0U && config_.thrusters[j].failure_group == g);
      }
      // From the present angles first. A case found short while an azimuth it keeps idles is
      // tried again from spread start angles before it counts as unattainable: an idle
      // azimuth's angle says nothing about where the case needs it (the bow azimuth idling aft
      // at its forbidden sector when the case needs it ahead), a working one's is where the
      // demand has it (the capability analysis' multi-start, fewer starts).
      const double limit = config_.consequence_relative_residual;
      double residual = steady_state(tau, out).relative_residual;
      bool idle_azimuth = false;
      for (std::size_t j = 0; j < count_ && residual >= limit; ++j) {
        idle_azimuth =
            idle_azimuth ||
            (available_[j] && !out[j] && config_.thrusters[j].type == ThrusterType::kAzimuth &&
             thrust_N_[j] < kIdleThrustRatio * config_.thrusters[j].max_thrust_N);
      }
      for (std::size_t s = 0; idle_azimuth && s < kConsequenceRetries && residual >= limit; ++s) {
        std::array<double, kMaxThrusters> start{};
        start.fill(static_cast<double>(s) * 2.0 * kPi / static_cast<double>(kConsequenceRetries));
        residual = std::min(residual, steady_state_from(tau, out, start).relative_residual);
      }
      case_ok_[i] = residual < limit;
      if (!case_ok_[i]) {
        counters_.consequence_failures.increment();
      }
    }
    if (cases_done_ < count_) {
      ++cases_done_;
    }
  }
  sweep_complete_ = cases_done_ >= count_;
  // Until a sweep of the present layout is complete the previous verdict stands (a layout
  // change restarts the sweep: a standing alarm does not drop for the 0.7 s of a new sweep).
  bool alarm = consequence_alarm_;
  if (sweep_complete_) {
    alarm = false;
    for (std::size_t i = 0; i < count_; ++i) {
      alarm = alarm || !case_ok_[i];
    }
  }
  if (alarm && !consequence_alarm_) {
    counters_.consequence_alarms.increment();
  }
  consequence_alarm_ = alarm;
}

}  // namespace dp::allocation
