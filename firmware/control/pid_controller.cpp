#include "firmware/control/pid_controller.hpp"

#include <cmath>

namespace dp::control {
namespace {

bool positive(const Vector3& v) noexcept {
  return all_finite(v) && (v.array() > 0.0).all();
}

}  // namespace

Status PidController::configure(const ControlModel& model, const PidParams& params,
                                const ThrustLimits& limits) noexcept {
  if (!model.valid() || !positive(params.natural_frequency_radps) ||
      !positive(params.damping_ratio) || !std::isfinite(params.ki_ratio) || params.ki_ratio < 0.0 ||
      !positive(limits.max_abs)) {
    counters_.rejected_params.increment();
    return Status::kInvalidArgument;
  }
  const Vector3& wn = params.natural_frequency_radps;
  const Matrix3& md = model.mass();
  kp_ = md * wn.cwiseProduct(wn).asDiagonal();
  kd_ = md * (2.0 * params.damping_ratio.cwiseProduct(wn)).asDiagonal();
  ki_ = params.ki_ratio * kp_ * wn.asDiagonal();
  params_ = params;
  limits_ = limits;
  enabled_ = true;
  reset();
  return Status::kOk;
}

void PidController::reset() noexcept {
  integral_.setZero();
}

Status PidController::step(const ControllerInput& in, double dt_s, ControllerOutput& out) noexcept {
  out.tau.setZero();
  out.u_law.setZero();
  out.saturated = false;
  if (!enabled_) {
    counters_.not_initialised.increment();
    return Status::kNotInitialised;
  }
  if (!all_finite(in.eta) || !all_finite(in.nu) || !all_finite(in.eta_d) ||
      !all_finite(in.eta_d_dot) || !all_finite(in.mu_hat) || !all_finite(in.tau_env_hat) ||
      !std::isfinite(dt_s) || !(dt_s > 0.0)) {
    counters_.non_finite_input.increment();
    return Status::kNotFinite;
  }
  const Matrix3 rot = rotation_ned_from_body(in.eta.z());
  Vector3 err = in.eta - in.eta_d;
  err.z() = wrap_to_pi(err.z());
  const Vector3 u = -rot.transpose() * (kp_ * err + ki_ * integral_) -
                    kd_ * (in.nu - rot.transpose() * in.eta_d_dot);
  const Vector3 tau = u + in.mu_hat - in.tau_env_hat;
  const Vector3 clipped = tau.cwiseMax(-limits_.max_abs).cwiseMin(limits_.max_abs);
  out.u_law = u;
  out.tau = clipped;
  out.saturated = (clipped.array() != tau.array()).any();
  if (out.saturated) {
    counters_.saturated_steps.increment();
  } else {
    integral_ += dt_s * err;  // conditional integration: no wind-up while saturated
  }
  return Status::kOk;
}

}  // namespace dp::control
