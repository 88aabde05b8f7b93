#include "firmware/app/thruster_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "firmware/math/angles.hpp"

namespace dp::app {

Status ThrusterMonitor::init(const ThrusterMonitorConfig& cfg,
                             const allocation::AllocatorConfig& thrusters) noexcept {
  auto in = [](double v, double lo, double hi) noexcept {
    return std::isfinite(v) && v > lo && v <= hi;
  };
  if (!in(cfg.thrust_tolerance_ratio, 0.0, 2.0) || !std::isfinite(cfg.time_constant_spread) ||
      cfg.time_constant_spread < 1.0 || cfg.time_constant_spread > 10.0 ||
      !in(cfg.azimuth_tolerance_rad, 0.0, std::numbers::pi) ||
      !in(cfg.freeze_span_ratio, 0.0, 2.0) || cfg.hold_ns < 0 || cfg.freeze_ns <= 0 ||
      thrusters.thruster_count > kMaxThrusters) {
    return Status::kInvalidArgument;
  }
  for (std::size_t k = 0U; k < thrusters.thruster_count; ++k) {
    const allocation::ThrusterConfig& t = thrusters.thrusters[k];
    const bool azimuth = t.type == allocation::ThrusterType::kAzimuth;
    if (!in(t.max_thrust_N, 0.0, 1e12) || !in(t.rate_N_per_s, 0.0, 1e12) ||
        !std::isfinite(t.time_constant_s) || t.time_constant_s < 0.0 ||
        (azimuth && !in(t.slew_rad_per_s, 0.0, 1e3))) {
      return Status::kInvalidArgument;
    }
  }
  *this = ThrusterMonitor{};  // start-up only: state and counters from zero
  cfg_ = cfg;
  thrusters_ = thrusters;
  return Status::kOk;
}

void ThrusterMonitor::seed(Unit& u, const ThrusterFeedback& fb, TimeNs now_ns) const noexcept {
  u.watching = true;
  u.last_ns = now_ns;
  u.slow_ratio = fb.thrust_ratio;
  u.fast_ratio = fb.thrust_ratio;
  u.expected_azimuth_rad = fb.azimuth_rad;
  u.thrust_delay.reset();
  u.azimuth_delay.reset();
  u.last_fb_ratio = fb.thrust_ratio;
  u.fb_changed_ns = now_ns;
}

void ThrusterMonitor::update(std::size_t k, const ThrusterCommand& sent, bool usable,
                             const ThrusterFeedback& fb, TimeNs now_ns) noexcept {
  if (k >= thrusters_.thruster_count) {
    return;
  }
  Unit& u = units_[k];
  if (u.cause != ThrusterMismatch::kNone) {
    return;  // latched until reset()
  }
  const bool finite = std::isfinite(fb.thrust_ratio) && std::isfinite(fb.azimuth_rad);
  if (!usable || !finite || !sent.enable) {
    u.watching = false;  // not commanded or nothing to compare: re-seed when it is again
    return;
  }
  if (!u.watching) {
    seed(u, fb, now_ns);
    return;
  }
  const allocation::ThrusterConfig& t = thrusters_.thrusters[k];
  const double target = std::clamp(sent.demand_ratio, t.min_thrust_N / t.max_thrust_N, 1.0);
  const double dt_s = static_cast<double>(now_ns - u.last_ns) * 1e-9;
  u.last_ns = now_ns;
  if (dt_s > 0.0) {
    // The drive's response to what it was sent: the lag's exact step, then the rate limit.
    const double max_delta = t.rate_N_per_s / t.max_thrust_N * dt_s;
    auto respond = [&](double& ratio, double time_constant_s) noexcept {
      double delta = target - ratio;
      if (time_constant_s > 0.0) {
        delta *= 1.0 - std::exp(-dt_s / time_constant_s);
      }
      ratio += std::clamp(delta, -max_delta, max_delta);
    };
    respond(u.slow_ratio, t.time_constant_s * cfg_.time_constant_spread);
    respond(u.fast_ratio, t.time_constant_s / cfg_.time_constant_spread);
    if (t.type == allocation::ThrusterType::kAzimuth) {
      const double err = dp::wrap_to_pi(sent.azimuth_rad - u.expected_azimuth_rad);
      const double max_turn = t.slew_rad_per_s * dt_s;
      u.expected_azimuth_rad =
          dp::wrap_to_pi(u.expected_azimuth_rad + std::clamp(err, -max_turn, max_turn));
    }
  }
  // Frozen: the feedback has not changed while the drive was away from what it was sent. A drive
  // at its target may sit still; one away from it moves, and its feedback with it.
  if (fb.thrust_ratio != u.last_fb_ratio ||
      std::fabs(target - fb.thrust_ratio) <= cfg_.freeze_span_ratio) {
    u.last_fb_ratio = fb.thrust_ratio;
    u.fb_changed_ns = now_ns;
  }
  const bool frozen = now_ns - u.fb_changed_ns >= cfg_.freeze_ns;
  const double lo = std::min(u.slow_ratio, u.fast_ratio) - cfg_.thrust_tolerance_ratio;
  const double hi = std::max(u.slow_ratio, u.fast_ratio) + cfg_.thrust_tolerance_ratio;
  const bool thrust_off = fb.thrust_ratio < lo || fb.thrust_ratio > hi;
  const bool azimuth_off = t.type == allocation::ThrusterType::kAzimuth &&
                           std::fabs(dp::wrap_to_pi(fb.azimuth_rad - u.expected_azimuth_rad)) >
                               cfg_.azimuth_tolerance_rad;
  const bool thrust_held = u.thrust_delay.update(thrust_off, now_ns, cfg_.hold_ns);
  const bool azimuth_held = u.azimuth_delay.update(azimuth_off, now_ns, cfg_.hold_ns);
  ThrusterMismatch cause = ThrusterMismatch::kNone;
  if (thrust_held) {
    cause = ThrusterMismatch::kThrust;
  } else if (azimuth_held) {
    cause = ThrusterMismatch::kAzimuth;
  } else if (frozen) {
    cause = ThrusterMismatch::kFrozen;
  }
  if (cause != ThrusterMismatch::kNone) {
    u.cause = cause;
    u.watching = false;
    counters_.detections.increment();
  }
}

void ThrusterMonitor::restore_latch(std::size_t k) noexcept {
  if (k < thrusters_.thruster_count && units_[k].cause == ThrusterMismatch::kNone) {
    units_[k].cause = ThrusterMismatch::kRestored;
    units_[k].watching = false;
  }
}

bool ThrusterMonitor::reset() noexcept {
  bool cleared = false;
  for (Unit& u : units_) {
    cleared = cleared || u.cause != ThrusterMismatch::kNone;
    u.cause = ThrusterMismatch::kNone;
    u.watching = false;
  }
  if (cleared) {
    counters_.resets.increment();
  }
  return cleared;
}

}  // namespace dp::app
