// Baseline and fallback controller: Fossen's nonlinear MIMO PID for DP with a third-order
// reference filter (Fossen 2021, Handbook of Marine Craft Hydrodynamics and Motion Control,
// 2nd ed., Alg. 15.2 / MSS DPpid):
//   tau_pid = -R(psi)^T (Kp e + Ki z) - Kd (nu - R(psi)^T eta_ref_dot),
//   e = eta - eta_ref (heading wrapped to (-pi, pi]), z_dot = e,
//   Kp = Md wn^2, Kd = 2 zeta Md wn, Ki = ki_ratio Kp wn (recipe: ki_ratio = 1/10), Md = M.
// Reference filter per axis (critically damped for zeta_ref = 1, unit static gain):
//   eta_ref''' = w^3 (r - eta_ref) - (2 zeta + 1) w eta_ref'' - (2 zeta + 1) w^2 eta_ref',
//   with |eta_ref'| clipped to max_rate, and r the setpoint (heading taken the short way round).
// Then tau = tau_pid + mu_hat - tau_env_hat (the same feed-forward as eq. 49), clipped to the
// limits; the integrator is frozen while a limit is active (conditional anti-windup).
// Frames and units: frames.hpp.
#pragma once

#include "firmware/control/control_model.hpp"
#include "firmware/control/controller.hpp"
#include "hal/base/event_counter.hpp"

namespace dp::control {

struct PidParams {
  Vector3 natural_frequency_radps{Vector3::Zero()};      ///< wn per axis (surge, sway, yaw), > 0
  Vector3 damping_ratio{Vector3::Ones()};                ///< zeta per axis, > 0
  double ki_ratio{0.1};                                  ///< Ki = ki_ratio Kp wn, >= 0
  Vector3 ref_natural_frequency_radps{Vector3::Zero()};  ///< reference filter w, > 0
  Vector3 ref_damping_ratio{Vector3::Ones()};            ///< reference filter zeta, > 0
  Vector3 ref_max_rate{Vector3::Zero()};  ///< |eta_ref_dot| limit [m/s, m/s, rad/s], > 0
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

  /// Restarts the reference filter from the next measured position and clears the integrator.
  /// O(1).
  void reset() noexcept override;

  /// One step over dt_s. O(1).
  [[nodiscard]] Status step(const ControllerInput& in, double dt_s,
                            ControllerOutput& out) noexcept override;

  [[nodiscard]] bool enabled() const noexcept { return enabled_; }
  [[nodiscard]] const PidCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const Vector3& reference() const noexcept { return ref_pos_; }

 private:
  PidParams params_{};
  ThrustLimits limits_{};
  Matrix3 kp_{Matrix3::Zero()};
  Matrix3 kd_{Matrix3::Zero()};
  Matrix3 ki_{Matrix3::Zero()};
  Vector3 ref_pos_{Vector3::Zero()};
  Vector3 ref_vel_{Vector3::Zero()};
  Vector3 ref_acc_{Vector3::Zero()};
  Vector3 integral_{Vector3::Zero()};
  PidCounters counters_{};
  bool enabled_{false};
  bool ref_started_{false};
};

}  // namespace dp::control
