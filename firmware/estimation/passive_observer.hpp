// 3-DOF passive nonlinear observer with wave filtering and bias estimation (Fossen and Strand
// 1999, Automatica 35(1):3-16; Fossen 2021, Sec. 13.4):
//
//   xi_dot  = A_w xi + K1 y_tilde                    wave-frequency model, A_w = [0 I; -W0^2 -2
//   Lambda W0] eta_dot = R(psi) nu + K2 y_tilde                 eta = [x_N y_E psi] b_dot   =
//   -T_b^-1 b + K3 y_tilde                 bias (slowly varying environment), NED M nu_dot = -D nu
//   + R(psi)^T b + tau + tau_ff + R(psi)^T K4 y_tilde y_tilde = y - eta_hat - C_w xi_hat,   C_w xi
//   = xi_2 (the wave-frequency motion)
//
// with R(psi) taken at the measured heading (as in the paper's proof) and the heading error wrapped
// to [-pi, pi). Gains (MSS recipe, shared reference README): K1 = [-2 (zeta_n - lambda)(w_c/w_0) I;
// 2 w_0 (zeta_n - lambda) I], K2 = diag(w_c), K4 = diag(M) k4, K3 = k3_over_k4 K4, T_b = diag(T).
// tau_ff is the known feed-forward force (wind estimate, minus fluid memory when configured).
//
// Integration: classical RK4 over one period with the inputs held (zero-order hold). Dead
// reckoning: DOFs without a measurement this period get no injection (y_tilde = 0) and their
// bias is frozen, so the vessel model runs on the thrust it knows.
#pragma once

#include <array>

#include "firmware/estimation/types.hpp"
#include "hal/base/status.hpp"

namespace dp::estimation {

struct ObserverConfig {
  Matrix3 mass{Matrix3::Identity()};  ///< M (symmetric positive definite), kg, kg m^2
  Matrix3 damping{Matrix3::Zero()};   ///< D
  double period_s{0.1};  ///< step (s); in a DpNodeConfig DpNode::init sets it from period_ns
  Vector3 wave_frequency_rad_s{Vector3::Constant(0.8976)};  ///< w_0 per DOF
  Vector3 wave_damping{Vector3::Constant(0.1)};             ///< lambda per DOF
  double notch_zeta{1.0};                                   ///< zeta_n > lambda
  Vector3 cutoff_rad_s{Vector3::Constant(1.1)};             ///< w_c per DOF (w_c > w_0)
  Vector3 bias_time_constant_s{Vector3::Constant(1000.0)};
  Vector3 k4_mass_normalised{0.1, 0.1, 0.01};
  double k3_over_k4{0.1};
};

struct ObserverState {
  Vector3 xi1{Vector3::Zero()};
  Vector3 xi2{Vector3::Zero()};   ///< wave-frequency motion estimate (NED, [m m rad])
  Vector3 eta{Vector3::Zero()};   ///< low-frequency position and heading
  Vector3 bias{Vector3::Zero()};  ///< NED, [N N N m]
  Vector3 nu{Vector3::Zero()};    ///< body, [m/s m/s rad/s]
};

class PassiveObserver {
 public:
  /// Validates (finite, M symmetric positive definite, 0 < lambda < zeta_n, 0 < w_0 < w_c,
  /// T > 0, k4 > 0, k3 > 0, period > 0 and w_c * period < 0.5 for RK4 accuracy) and resets the
  /// state. kInvalidArgument on failure (nothing changed). O(1).
  [[nodiscard]] Status init(const ObserverConfig& cfg) noexcept;

  /// Sets the state (e.g. the first fix), zero wave motion and velocity. O(1).
  void reset(const Vector3& eta, const Vector3& bias_ned) noexcept;
  /// Re-expresses the state in a local frame whose origin is at `origin_ne_m` of this one (a
  /// datum move, Estimator): the position moves, nothing else (wave motion, bias and velocity
  /// are differences or body quantities). O(1).
  void move_origin(const Vector2& origin_ne_m) noexcept { s_.eta.head<2>() -= origin_ne_m; }

  /// One period. y: measured [x_N y_E psi]; measured[i] false -> DOF i dead reckons;
  /// psi_meas: heading used in R(psi); tau: thrust (body); tau_ff: known feed-forward (body).
  /// O(1) (four derivative evaluations of fixed 3x3 algebra).
  /// injection_scale (per DOF, in [0, 1]) multiplies the innovation y_tilde in every injection
  /// (K1..K4): less weight for a measurement that carries more noise per unit time (a held
  /// slow fix, Estimator). Ones: the Fossen and Strand observer as published.
  void step(const Vector3& y, const std::array<bool, 3>& measured, double psi_meas,
            const Vector3& tau, const Vector3& tau_ff,
            const Vector3& injection_scale = Vector3::Ones()) noexcept;

  /// Predicted measurement eta_hat + xi2_hat (used by the prediction tests). O(1).
  [[nodiscard]] Vector3 predicted_measurement() const noexcept { return s_.eta + s_.xi2; }
  [[nodiscard]] const ObserverState& state() const noexcept { return s_; }
  [[nodiscard]] bool initialised() const noexcept { return initialised_; }

 private:
  [[nodiscard]] ObserverState derivative(const ObserverState& x, const Vector3& y,
                                         const std::array<bool, 3>& measured, const Matrix3& r,
                                         const Vector3& tau_total,
                                         const Vector3& scale) const noexcept;

  ObserverConfig cfg_{};
  Matrix3 mass_inv_{Matrix3::Identity()};
  Vector3 k1a_{Vector3::Zero()};  ///< K1 rows for xi1
  Vector3 k1b_{Vector3::Zero()};  ///< K1 rows for xi2
  Vector3 k2_{Vector3::Zero()};
  Vector3 k3_{Vector3::Zero()};
  Vector3 k4_{Vector3::Zero()};
  Vector3 w0_sq_{Vector3::Zero()};
  Vector3 two_lambda_w0_{Vector3::Zero()};
  ObserverState s_{};
  bool initialised_{false};
};

}  // namespace dp::estimation
