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

void Thruster::set_fault(ThrusterFault fault) {
  fault_ = fault;
  if (fault == ThrusterFault::kNone) feedback_.valid = true;
}

void Thruster::advance(double dt, double time_s) {
  if (fault_ != ThrusterFault::kStuck) {
    const double target =
        fault_ == ThrusterFault::kTrip
            ? 0.0
            : std::clamp(demand_.thrust_N, -spec_.max_reverse_thrust_N, spec_.max_forward_thrust_N);
    // Exact step of the first-order lag, then the rate limit.
    double delta = (target - thrust_N_) * (1.0 - std::exp(-dt / spec_.time_constant_s));
    const double max_delta = spec_.thrust_rate_limit_N_s * dt;
    delta = std::clamp(delta, -max_delta, max_delta);
    thrust_N_ += delta;
    if (spec_.type == ThrusterType::kAzimuth && fault_ != ThrusterFault::kTrip) {
      const double err = wrap_to_pi(demand_.azimuth_rad - azimuth_rad_);
      const double max_turn = spec_.azimuth_slew_rate_rad_s * dt;
      azimuth_rad_ = wrap_to_pi(azimuth_rad_ + std::clamp(err, -max_turn, max_turn));
    }
  }
  if (fault_ != ThrusterFault::kFeedbackLoss) {
    feedback_ = {time_s, thrust_N_, azimuth_rad_, true, fault_ == ThrusterFault::kTrip};
  } else {
    feedback_.valid = false;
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
