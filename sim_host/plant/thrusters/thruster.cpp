#include "sim_host/plant/thrusters/thruster.hpp"

#include <algorithm>
#include <cmath>

namespace dp::plant {

Thruster::Thruster(const ThrusterSpec& spec) : spec_(spec) {
  switch (spec.type) {
    case ThrusterType::kTunnel:
      azimuth_rad_ = 0.5 * kPi;
      break;
    case ThrusterType::kMainPropeller:
      azimuth_rad_ = 0.0;
      break;
    case ThrusterType::kAzimuth:
      azimuth_rad_ = spec.initial_azimuth_rad;
      break;
  }
  demand_.azimuth_rad = azimuth_rad_;
  feedback_ = {0.0, 0.0, azimuth_rad_, true, false};
}

void Thruster::set_fault(ThrusterFault fault, double stuck_thrust_N) {
  fault_ = fault;
  const double lo = -spec_.max_reverse_thrust_N;
  const double hi = spec_.max_forward_thrust_N;
  switch (fault) {
    case ThrusterFault::kStuck:
      fault_target_N_ =
          std::isfinite(stuck_thrust_N) ? std::clamp(stuck_thrust_N, lo, hi) : thrust_N_;
      break;
    case ThrusterFault::kDriveOff:
      // Full thrust against the demand at onset; a unit that cannot reverse runs to full ahead.
      fault_target_N_ = demand_.thrust_N > 0.0 && lo < 0.0 ? lo : hi;
      break;
    case ThrusterFault::kNone:
      feedback_.valid = true;
      break;
    default:
      break;
  }
}

void Thruster::advance(double dt, double time_s) {
  const double demanded =
      std::clamp(demand_.thrust_N, -spec_.max_reverse_thrust_N, spec_.max_forward_thrust_N);
  double target = demanded;
  bool slews = spec_.type == ThrusterType::kAzimuth;
  switch (fault_) {
    case ThrusterFault::kTrip:
      target = 0.0;
      slews = false;
      break;
    case ThrusterFault::kStuck:
      target = demand_.stop ? 0.0 : fault_target_N_;
      slews = false;
      break;
    case ThrusterFault::kDriveOff:
      target = demand_.stop ? 0.0 : fault_target_N_;
      break;
    case ThrusterFault::kAzimuthStuck:
      slews = false;
      break;
    default:
      break;
  }
  // Exact step of the first-order lag, then the rate limit.
  double delta = (target - thrust_N_) * (1.0 - std::exp(-dt / spec_.time_constant_s));
  const double max_delta = spec_.thrust_rate_limit_N_s * dt;
  delta = std::clamp(delta, -max_delta, max_delta);
  thrust_N_ += delta;
  if (slews) {
    const double err = wrap_to_pi(demand_.azimuth_rad - azimuth_rad_);
    const double max_turn = spec_.azimuth_slew_rate_rad_s * dt;
    azimuth_rad_ = wrap_to_pi(azimuth_rad_ + std::clamp(err, -max_turn, max_turn));
  }
  switch (fault_) {
    case ThrusterFault::kFeedbackLoss:
      feedback_.valid = false;
      break;
    case ThrusterFault::kFeedbackFrozen:
      feedback_.time_s = time_s;  // sent on time, with the values at onset
      break;
    default:
      feedback_ = {time_s, thrust_N_, azimuth_rad_, true, fault_ == ThrusterFault::kTrip};
      break;
  }
}

Vector6 Thruster::generalised_force() const {
  const Vector3 f(thrust_N_ * std::cos(azimuth_rad_), thrust_N_ * std::sin(azimuth_rad_), 0.0);
  Vector6 tau;
  tau.head<3>() = f;
  tau.tail<3>() = spec_.position_m.cross(f);
  return tau;
}

}  // namespace dp::plant
