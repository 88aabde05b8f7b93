// A simple simulation of the 3-DOF control model (paper eq. 15 structure, general M):
//   eta_dot = R(psi) nu,  M nu_dot + D nu = tau   (no environment, no fluid memory),
// integrated with classical RK4 at a fixed step, and a closed-loop "move" runner with step
// metrics (rise, settling, overshoot per axis, peak thrust). Written independently of the
// firmware's ControlModel/OutputJet so tests compare against a separate implementation.
// Header-only and exception-free so the firmware unit tests (also cross/qemu builds) can use it.
// Frames: NED x north, y east, psi clockwise from north (rad); body u, v, r.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "firmware/control/controller.hpp"

namespace dp::sim {

using State6 = Eigen::Matrix<double, 6, 1>;  // [x, y, psi, u, v, r]

class Model3DofSim {
 public:
  Model3DofSim(const Matrix3& mass, const Matrix3& damping)
      : mass_inv_(mass.inverse()), damping_(damping) {}

  [[nodiscard]] State6 derivative(const State6& s, const Vector3& tau) const {
    const double c = std::cos(s(2));
    const double sn = std::sin(s(2));
    const Vector3 nu = s.tail<3>();
    State6 d;
    d(0) = c * nu(0) - sn * nu(1);
    d(1) = sn * nu(0) + c * nu(1);
    d(2) = nu(2);
    d.tail<3>() = mass_inv_ * (tau - damping_ * nu);
    return d;
  }

  /// One RK4 step with tau held constant (zero-order hold).
  void rk4(State6& s, const Vector3& tau, double dt_s) const {
    const State6 k1 = derivative(s, tau);
    const State6 k2 = derivative(s + 0.5 * dt_s * k1, tau);
    const State6 k3 = derivative(s + 0.5 * dt_s * k2, tau);
    const State6 k4 = derivative(s + dt_s * k3, tau);
    s += dt_s / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }

 private:
  Matrix3 mass_inv_;
  Matrix3 damping_;
};

struct MoveMetrics {
  Vector3 rise_time_s{Vector3::Constant(-1.0)};  ///< first time |progress| >= 90 % (-1: never)
  Vector3 settling_time_s{
      Vector3::Constant(-1.0)};           ///< after this, |e| stays within band (-1: never)
  Vector3 overshoot{Vector3::Zero()};     ///< beyond the target in the step's direction [m, m, rad]
  Vector3 peak_abs_tau{Vector3::Zero()};  ///< [N, N, N m]
  Vector3 final_error{Vector3::Zero()};   ///< at the end [m, m, rad]
  Vector3 max_error_after_hold{Vector3::Zero()};  ///< max |e| from hold_from_s to the end
  double max_tau_rate{0.0};  ///< max |d tau_i / dt| / limit_i over the run (1/s), smoothness
  int failed_steps{0};       ///< controller steps that returned an error
};

struct MoveScenario {
  Vector3 eta0{Vector3::Zero()};
  Vector3 eta_d{Vector3::Zero()};
  double control_period_s{0.1};
  int rk4_substeps{1};
  double duration_s{600.0};
  Vector3 band{
      Vector3::Zero()};  ///< settling band; zero entries: 2 % of the step (1 m / 1 deg if no step)
  double hold_from_s{-1.0};  ///< start of the hold window for max_error_after_hold
};

/// Runs controller + plant from rest at eta0 to eta_d and measures the response. on_sample
/// (time, state, output) is called after each control step (before integrating).
template <typename Ctl, typename OnSample>
MoveMetrics run_move(Ctl& ctl, const Model3DofSim& plant, const MoveScenario& sc,
                     const Vector3& limits, OnSample&& on_sample) {
  MoveMetrics m;
  State6 s = State6::Zero();
  s.head<3>() = sc.eta0;
  Vector3 step = sc.eta_d - sc.eta0;
  step.z() = std::remainder(step.z(), 2.0 * std::numbers::pi);
  Vector3 band = sc.band;
  for (int i = 0; i < 3; ++i) {
    if (!(band(i) > 0.0)) {
      band(i) =
          std::abs(step(i)) > 1e-9 ? 0.02 * std::abs(step(i)) : (i < 2 ? 1.0 : dp::kRadPerDeg);
    }
  }
  const int n = static_cast<int>(std::lround(sc.duration_s / sc.control_period_s));
  Vector3 last_tau = Vector3::Zero();
  for (int k = 0; k <= n; ++k) {
    const double t = k * sc.control_period_s;
    control::ControllerInput in;
    in.eta = s.head<3>();
    in.nu = s.tail<3>();
    in.eta_d = sc.eta_d;
    control::ControllerOutput out;
    if (ctl.step(in, sc.control_period_s, out) != Status::kOk) {
      ++m.failed_steps;
    }
    on_sample(t, s, out);
    Vector3 err = s.head<3>() - sc.eta_d;
    err.z() = std::remainder(err.z(), 2.0 * std::numbers::pi);
    for (int i = 0; i < 3; ++i) {
      if (std::abs(step(i)) > 1e-9) {
        const double progress = 1.0 + err(i) / step(i);  // 0 at start, 1 at target
        if (m.rise_time_s(i) < 0.0 && progress >= 0.9) {
          m.rise_time_s(i) = t;
        }
        m.overshoot(i) = std::max(m.overshoot(i), (progress - 1.0) * std::abs(step(i)));
      }
      if (std::abs(err(i)) > band(i)) {
        m.settling_time_s(i) = -1.0;
      } else if (m.settling_time_s(i) < 0.0) {
        m.settling_time_s(i) = t;
      }
      m.peak_abs_tau(i) = std::max(m.peak_abs_tau(i), std::abs(out.tau(i)));
      if (k > 0) {
        m.max_tau_rate = std::max(
            m.max_tau_rate, std::abs(out.tau(i) - last_tau(i)) / sc.control_period_s / limits(i));
      }
      if (sc.hold_from_s >= 0.0 && t >= sc.hold_from_s) {
        m.max_error_after_hold(i) = std::max(m.max_error_after_hold(i), std::abs(err(i)));
      }
    }
    m.final_error = err;
    last_tau = out.tau;
    if (k == n) {
      break;
    }
    const double h = sc.control_period_s / sc.rk4_substeps;
    for (int j = 0; j < sc.rk4_substeps; ++j) {
      plant.rk4(s, out.tau, h);
    }
  }
  return m;
}

template <typename Ctl>
MoveMetrics run_move(Ctl& ctl, const Model3DofSim& plant, const MoveScenario& sc,
                     const Vector3& limits) {
  return run_move(ctl, plant, sc, limits,
                  [](double, const State6&, const control::ControllerOutput&) {});
}

}  // namespace dp::sim
