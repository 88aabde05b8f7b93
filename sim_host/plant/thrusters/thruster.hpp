// One thruster: demanded thrust (and azimuth) in, actual thrust out through a first-order lag
// plus a rate limit (propeller speed or pitch dynamics, Fossen 2021, Ch. 9 and 11), an azimuth
// slew limit, and settable faults: trip (the drive knows and reports it), and the failures the
// drive does not know about: stuck, drive-off, azimuth stuck, feedback lost or frozen. Those
// are what the firmware's command/feedback monitor must find (issue 13).
#pragma once

#include <limits>
#include <string>

#include "sim_host/plant/core/types.hpp"

namespace dp::plant {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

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

enum class ThrusterFault {
  kNone,
  kTrip,            // thrust to zero; the feedback says tripped
  kStuck,           // thrust (at its value, or run to a given one) and azimuth stay; silent
  kDriveOff,        // thrust runs to full against the demand at onset; silent
  kAzimuthStuck,    // the azimuth stays, thrust follows the demand; silent
  kFeedbackLoss,    // the unit works; feedback invalid (values frozen at the loss)
  kFeedbackFrozen,  // the unit works; feedback valid but repeating the values at onset
};

struct ThrusterDemand {
  double thrust_N = 0.0;
  double azimuth_rad = 0.0;  // ignored for tunnel and main propeller
  // The controller's stop request (a fresh command with Enable = 0): it opens the drive's run
  // permission, a path the stuck and drive-off faults do not defeat (class rules ask for a stop
  // independent of the thrust control loop), so the thrust decays through the lag to zero.
  bool stop = false;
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
  // stuck_thrust_N: for kStuck, the thrust the unit runs to and stays at; NaN = where it is.
  void set_fault(ThrusterFault fault, double stuck_thrust_N = kNaN);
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
  double fault_target_N_ = 0.0;  // kStuck, kDriveOff: where the thrust goes instead of the demand
  double thrust_N_ = 0.0;
  double azimuth_rad_ = 0.0;
  ThrusterFeedback feedback_;
};

}  // namespace dp::plant
