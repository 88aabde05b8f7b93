// Baseline and fallback controller: Fossen's nonlinear MIMO PID for DP (Fossen 2021, Handbook
// of Marine Craft Hydrodynamics and Motion Control, 2nd ed., Alg. 15.2 / MSS DPpid):
//   tau_pid = -R(psi)^T (Kp e + Ki z) - Kd (nu - R(psi)^T eta_d_dot),
//   e = eta - eta_d (heading wrapped to (-pi, pi]), z_dot = e,
//   Kp = Md wn^2, Kd = 2 zeta Md wn, Ki = ki_ratio Kp wn (recipe: ki_ratio = 1/10), Md = M.
// eta_d and eta_d_dot come from the node's one reference model (app::SetpointReference, a
// third-order filter of the operator's setpoint); the PID has no filter of its own, so a raw
// step setpoint reaches it as a step.
// Then tau = tau_pid + mu_hat - tau_env_hat (the same feed-forward as eq. 49), clipped to the
// limits; the integrator is frozen while a limit is active (conditional anti-windup).
// Frames and units: frames.hpp.
#pragma once

#include "firmware/control/control_model.hpp"
#include "firmware/control/controller.hpp"
#include "hal/base/event_counter.hpp"

namespace dp::control {

struct PidParams {
  Vector3 natural_frequency_radps{Vector3::Zero()};  ///< wn per axis (surge, sway, yaw), > 0
  Vector3 damping_ratio{Vector3::Ones()};            ///< zeta per axis, > 0
  double ki_ratio{0.1};                              ///< Ki = ki_ratio Kp wn, >= 0
};

struct PidCounters {
  EventCounter rejected_params;
  EventCounter not_initialised;
  EventCounter non_finite_input;  ///< also a non-positive or non-finite dt
  EventCounter saturated_steps;
};

class PidController final : public Controller {
 public:
  /// Validates and stores the gains (from the model's M). Invalid: kInvalidArgument, counted,
  /// nothing changed. O(1).
  [[nodiscard]] Status configure(const ControlModel& model, const PidParams& params,
                                 const ThrustLimits& limits) noexcept;

  /// Clears the integrator. O(1).
  void reset() noexcept override;

  /// One step over dt_s. O(1).
  [[nodiscard]] Status step(const ControllerInput& in, double dt_s,
                            ControllerOutput& out) noexcept override;

  [[nodiscard]] bool enabled() const noexcept { return enabled_; }
  [[nodiscard]] const PidCounters& counters() const noexcept { return counters_; }

 private:
  PidParams params_{};
  ThrustLimits limits_{};
  Matrix3 kp_{Matrix3::Zero()};
  Matrix3 kd_{Matrix3::Zero()};
  Matrix3 ki_{Matrix3::Zero()};
  Vector3 integral_{Vector3::Zero()};
  PidCounters counters_{};
  bool enabled_{false};
};

}  // namespace dp::control
