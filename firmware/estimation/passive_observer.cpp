#include "firmware/estimation/passive_observer.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace dp::estimation {

Status PassiveObserver::init(const ObserverConfig& cfg) noexcept {
  const bool finite = cfg.mass.allFinite() && cfg.damping.allFinite() &&
                      std::isfinite(cfg.period_s) && cfg.wave_frequency_rad_s.allFinite() &&
                      cfg.wave_damping.allFinite() && std::isfinite(cfg.notch_zeta) &&
                      cfg.cutoff_rad_s.allFinite() && cfg.bias_time_constant_s.allFinite() &&
                      cfg.k4_mass_normalised.allFinite() && std::isfinite(cfg.k3_over_k4);
  if (!finite || cfg.period_s <= 0.0 || (cfg.mass - cfg.mass.transpose()).norm() > 0.0 ||
      cfg.mass.llt().info() != Eigen::Success || (cfg.wave_damping.array() <= 0.0).any() ||
      (cfg.wave_damping.array() >= cfg.notch_zeta).any() ||
      (cfg.wave_frequency_rad_s.array() <= 0.0).any() ||
      (cfg.cutoff_rad_s.array() <= cfg.wave_frequency_rad_s.array()).any() ||
      (cfg.cutoff_rad_s.array() * cfg.period_s >= 0.5).any() ||
      (cfg.bias_time_constant_s.array() <= 0.0).any() ||
      (cfg.k4_mass_normalised.array() <= 0.0).any() || cfg.k3_over_k4 <= 0.0) {
    return Status::kInvalidArgument;
  }
  cfg_ = cfg;
  mass_inv_ = cfg.mass.inverse();
  const Vector3 gap = Vector3::Constant(cfg.notch_zeta) - cfg.wave_damping;
  k1a_ = -2.0 * gap.cwiseProduct(cfg.cutoff_rad_s).cwiseQuotient(cfg.wave_frequency_rad_s);
  k1b_ = 2.0 * gap.cwiseProduct(cfg.wave_frequency_rad_s);
  k2_ = cfg.cutoff_rad_s;
  k4_ = cfg.mass.diagonal().cwiseProduct(cfg.k4_mass_normalised);
  k3_ = cfg.k3_over_k4 * k4_;
  w0_sq_ = cfg.wave_frequency_rad_s.cwiseProduct(cfg.wave_frequency_rad_s);
  two_lambda_w0_ = 2.0 * cfg.wave_damping.cwiseProduct(cfg.wave_frequency_rad_s);
  s_ = ObserverState{};
  initialised_ = true;
  return Status::kOk;
}

void PassiveObserver::reset(const Vector3& eta, const Vector3& bias_ned) noexcept {
  s_ = ObserverState{};
  s_.eta = eta;
  s_.bias = bias_ned;
}

ObserverState PassiveObserver::derivative(const ObserverState& x, const Vector3& y,
                                          const std::array<bool, 3>& measured, const Matrix3& r,
                                          const Vector3& tau_total,
                                          const Vector3& scale) const noexcept {
  Vector3 y_tilde = y - x.eta - x.xi2;
  y_tilde.z() = wrap_to_pi(y_tilde.z());
  y_tilde = y_tilde.cwiseProduct(scale);
  Vector3 bias_decay = x.bias.cwiseQuotient(cfg_.bias_time_constant_s);
  for (Eigen::Index i = 0; i < 3; ++i) {
    if (!measured[static_cast<std::size_t>(i)]) {
      y_tilde(i) = 0.0;
      bias_decay(i) = 0.0;  // dead reckoning: keep the last bias
    }
  }
  ObserverState d;
  d.xi1 = x.xi2 + k1a_.cwiseProduct(y_tilde);
  d.xi2 =
      -w0_sq_.cwiseProduct(x.xi1) - two_lambda_w0_.cwiseProduct(x.xi2) + k1b_.cwiseProduct(y_tilde);
  d.eta = r * x.nu + k2_.cwiseProduct(y_tilde);
  d.bias = -bias_decay + k3_.cwiseProduct(y_tilde);
  d.nu = mass_inv_ *
         (-cfg_.damping * x.nu + r.transpose() * (x.bias + k4_.cwiseProduct(y_tilde)) + tau_total);
  return d;
}

namespace {
ObserverState axpy(const ObserverState& x, double h, const ObserverState& d) noexcept {
  ObserverState o;
  o.xi1 = x.xi1 + h * d.xi1;
  o.xi2 = x.xi2 + h * d.xi2;
  o.eta = x.eta + h * d.eta;
  o.bias = x.bias + h * d.bias;
  o.nu = x.nu + h * d.nu;
  return o;
}
}  // namespace

void PassiveObserver::step(const Vector3& y, const std::array<bool, 3>& measured, double psi_meas,
                           const Vector3& tau, const Vector3& tau_ff,
                           const Vector3& injection_scale) noexcept {
  // Wave model in companion form: xi1_dot = xi2, xi2_dot = -w0^2 xi1 - 2 lambda w0 xi2, output
  // xi2 = the wave-frequency motion (transfer function s / (s^2 + 2 lambda w0 s + w0^2)).
  const double h = cfg_.period_s;
  const Matrix3 r = rotation_ned_from_body(psi_meas);
  const Vector3 tau_total = tau + tau_ff;
  const Vector3 scale = injection_scale.cwiseMax(0.0).cwiseMin(1.0);
  const ObserverState d1 = derivative(s_, y, measured, r, tau_total, scale);
  const ObserverState d2 = derivative(axpy(s_, 0.5 * h, d1), y, measured, r, tau_total, scale);
  const ObserverState d3 = derivative(axpy(s_, 0.5 * h, d2), y, measured, r, tau_total, scale);
  const ObserverState d4 = derivative(axpy(s_, h, d3), y, measured, r, tau_total, scale);
  ObserverState n;
  n.xi1 = s_.xi1 + (h / 6.0) * (d1.xi1 + 2.0 * d2.xi1 + 2.0 * d3.xi1 + d4.xi1);
  n.xi2 = s_.xi2 + (h / 6.0) * (d1.xi2 + 2.0 * d2.xi2 + 2.0 * d3.xi2 + d4.xi2);
  n.eta = s_.eta + (h / 6.0) * (d1.eta + 2.0 * d2.eta + 2.0 * d3.eta + d4.eta);
  n.bias = s_.bias + (h / 6.0) * (d1.bias + 2.0 * d2.bias + 2.0 * d3.bias + d4.bias);
  n.nu = s_.nu + (h / 6.0) * (d1.nu + 2.0 * d2.nu + 2.0 * d3.nu + d4.nu);
  n.eta.z() = wrap_to_pi(n.eta.z());
  s_ = n;
}

}  // namespace dp::estimation
