// The interface every station-keeping controller implements (analytic NMPC, PID baseline), so
// the DP loop can switch between them. Frames and units: see frames.hpp.
#pragma once

#include "firmware/control/frames.hpp"
#include "hal/base/status.hpp"

namespace dp::control {

struct ControllerInput {
  Vector3 eta{Vector3::Zero()};  ///< NED [x_m, y_m, psi_rad]
  Vector3 nu{Vector3::Zero()};   ///< body [u_mps, v_mps, r_radps]
  /// Reference position, NED [x_m, y_m, psi_rad]: the output of the node's one reference model
  /// (app::SetpointReference), or the raw setpoint in raw-step mode. The NMPC holds it over its
  /// horizon; the PID tracks it.
  Vector3 eta_d{Vector3::Zero()};
  /// Its time derivative, NED [m/s, m/s, rad/s] (zero in raw-step mode and at rest). The PID's
  /// derivative term uses it; the NMPC does not (the paper's law holds eta_d constant).
  Vector3 eta_d_dot{Vector3::Zero()};
  Vector3 mu_hat{Vector3::Zero()};       ///< fluid-memory estimate, body [N, N, N m] (eq. 49)
  Vector3 tau_env_hat{Vector3::Zero()};  ///< environment-force estimate, body [N, N, N m]
};

struct ControllerOutput {
  /// Thrust command to allocation, body [X_N, Y_N, N_Nm], within the limits. Zero on any error.
  Vector3 tau{Vector3::Zero()};
  /// The law's u before feed-forward (eq. 49) and saturation (NMPC: eq. 48 or the constrained
  /// optimum; PID: the PID sum).
  Vector3 u_law{Vector3::Zero()};
  bool saturated{false};  ///< a limit was active this step
};

class Controller {
 public:
  Controller() = default;
  Controller(const Controller&) = default;
  Controller(Controller&&) = default;
  Controller& operator=(const Controller&) = default;
  Controller& operator=(Controller&&) = default;
  virtual ~Controller() = default;

  /// One control step over period dt_s (> 0; the NMPC ignores it). On any error the output is a
  /// zero demand and the status says why. Constant time, no allocation (see implementations).
  [[nodiscard]] virtual Status step(const ControllerInput& in, double dt_s,
                                    ControllerOutput& out) noexcept = 0;

  /// Called when DP engages: a law with state (the PID's integrator) restarts
  /// from the next measurement. Default: nothing (a law static in the state). O(1).
  virtual void reset() noexcept {}
};

}  // namespace dp::control
