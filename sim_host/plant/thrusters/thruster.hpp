// One thruster: demanded thrust (and azimuth) in, actual thrust out through a first-order lag
// plus a rate limit (propeller speed or pitch dynamics, Fossen 2021, Ch. 9 and 11), an azimuth
// slew limit, and settable faults (trip, stuck, feedback loss).
#pragma once

#include <string>

#include "sim_host/plant/core/types.hpp"

namespace dp::plant {

enum class ThrusterType { kTunnel, kMainPropeller, kAzimuth };

struct ThrusterSpec {
  std::string id;
  ThrusterType type = ThrusterType::kTunnel;
  Vector3 position_m = Vector3::Zero();  // body axes from the CO
  double max_forward_thrust_N = 0.0;     // along +direction (tunnel: +y, propeller: +x)
  double max_reverse_thrust_N = 0.0;     // magnitude of the largest negative thrust
  double time_constant_s = 1.0;
  double thrust_rate_limit_N_s = 1e9;
  double azimuth_slew_rate_rad_s = 0.0;  // azimuth only
  double initial_azimuth_rad = 0.0;      // azimuth only
};

enum class ThrusterFault { kNone, kTrip, kStuck, kFeedbackLoss };

struct ThrusterDemand {
  double thrust_N = 0.0;
  double azimuth_rad = 0.0;  // ignored for tunnel and main propeller
};

struct ThrusterFeedback {
  double time_s = 0.0;
  double thrust_N = 0.0;
  double azimuth_rad = 0.0;
  bool valid = true;  // false under a feedback-loss fault (values frozen at the loss)
  bool tripped = false;
};

class Thruster {
 public:
  explicit Thruster(const ThrusterSpec& spec);

  const ThrusterSpec& spec() const { return spec_; }
  void set_demand(const ThrusterDemand& demand) { demand_ = demand; }
  void set_fault(ThrusterFault fault);
  ThrusterFault fault() const { return fault_; }

  // Advances the actuator by dt.
  void advance(double dt_s, double time_s);

  double thrust_N() const { return thrust_N_; }
  double azimuth_rad() const { return azimuth_rad_; }
  ThrusterFeedback feedback() const { return feedback_; }
  // Generalised force on the hull: [F; r x F] with F in the horizontal body plane.
  Vector6 generalised_force() const;

 private:
  ThrusterSpec spec_;
  ThrusterDemand demand_;
  ThrusterFault fault_ = ThrusterFault::kNone;
  double thrust_N_ = 0.0;
  double azimuth_rad_ = 0.0;
  ThrusterFeedback feedback_;
};

}  // namespace dp::plant
