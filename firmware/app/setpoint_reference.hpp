// Setpoint reference model: turns an operator setpoint step into a smooth reference for the
// controller (Fossen 2021, Sec. 12.1.1: third-order reference model, per axis)
//   eta_r''' = w^3 (r - eta_r) - (2 zeta + 1) w eta_r'' - (2 zeta + 1) w^2 eta_r',
// integrated with explicit Euler at the control period, with the horizontal speed |[x', y']|
// limited to max_speed_m_s and the yaw rate to max_yaw_rate_rad_s (velocity saturation; the
// state is kept consistent by clipping eta_r' before it is integrated). The heading error is
// taken the short way round. raw_step = true bypasses the model (eta_r = r at once), which is
// what the paper's figures show (Wang et al. 2016, Sec. 5: step setpoint).
#pragma once

#include "firmware/control/frames.hpp"
#include "hal/base/status.hpp"

namespace dp::app {

struct SetpointConfig {
  bool raw_step{false};                  ///< the paper's step (no reference model)
  double natural_frequency_rad_s{0.05};  ///< w, > 0
  double damping{1.0};                   ///< zeta, > 0 (1 = critically damped)
  double max_speed_m_s{0.5};             ///< horizontal reference speed limit, > 0
  double max_yaw_rate_rad_s{0.0175};     ///< reference yaw-rate limit, > 0
  double max_distance_m{500.0};  ///< setpoints farther than this from the estimate are refused
};

/// O(1) everywhere, no heap.
class SetpointReference {
 public:
  /// kInvalidArgument for non-finite or non-positive parameters or dt. O(1).
  [[nodiscard]] Status init(const SetpointConfig& cfg, double dt_s) noexcept;
  /// Starts the model at rest at eta (engage): reference = target = eta. O(1).
  void reset(const dp::Vector3& eta) noexcept;
  /// New target r (accepted setpoint). O(1).
  void set_target(const dp::Vector3& target) noexcept { target_ = target; }
  /// One period; returns the reference position. O(1).
  const dp::Vector3& step() noexcept;

  [[nodiscard]] const dp::Vector3& target() const noexcept { return target_; }
  [[nodiscard]] const dp::Vector3& position() const noexcept { return pos_; }
  [[nodiscard]] const dp::Vector3& velocity() const noexcept { return vel_; }
  [[nodiscard]] const SetpointConfig& config() const noexcept { return cfg_; }

 private:
  SetpointConfig cfg_{};
  double dt_s_{0.1};
  dp::Vector3 target_{dp::Vector3::Zero()};
  dp::Vector3 pos_{dp::Vector3::Zero()};
  dp::Vector3 vel_{dp::Vector3::Zero()};
  dp::Vector3 acc_{dp::Vector3::Zero()};
};

}  // namespace dp::app
