// Test-only truth generator: the 3-DOF low-frequency vessel of
// firmware/config/vessels/paper_ship_76m/control_model.json (through the estimator's config, which is
// built from the same Table-2 numbers), M nu_dot + D nu = tau + R^T b_env, eta_dot = R nu (paper
// eq. 9), plus a synthetic wave-frequency motion (sum of sinusoids at 0.6-1.0 rad/s, around the
// observer's w0 = 0.8976 rad/s) and white measurement noise. A PD station-keeping law with bias
// feed-forward (Fossen 2021 Alg. 15.2 without the integral: Kp = M wn^2, Kd = 2 zeta M wn) closes
// the loop either on the observer's estimates or on the raw measurements.
#pragma once

#include <array>
#include <cmath>
#include <random>

#include <Eigen/LU>

#include "firmware/estimation/estimator.hpp"
#include "firmware/vessel/default_vessel.hpp"

namespace dp::estimation::test {

inline constexpr double kDt = 0.1;
inline constexpr TimeNs kDtNs = 100 * kNsPerMs;

struct Waves {
  // Amplitudes per component: north, east (m), heading (rad). Hs 3 m head-quartering sea gives
  // WF motions of this order for a 76 m vessel (about +-1.5 m, +-1.5 deg peak).
  std::array<double, 5> w{0.6, 0.7, 0.8, 0.9, 1.0};
  std::array<double, 5> phase_n{0.1, 1.3, 2.2, 4.0, 5.1};
  std::array<double, 5> phase_e{0.7, 2.9, 1.1, 3.3, 0.4};
  std::array<double, 5> phase_h{2.0, 0.2, 4.4, 1.7, 3.0};
  double amp_n{0.3};
  double amp_e{0.3};
  double amp_h{0.004};
  [[nodiscard]] Vector3 at(double t) const {
    Vector3 e = Vector3::Zero();
    for (std::size_t i = 0; i < w.size(); ++i) {
      e.x() += amp_n * std::sin(w[i] * t + phase_n[i]);
      e.y() += amp_e * std::sin(w[i] * t + phase_e[i]);
      e.z() += amp_h * std::sin(w[i] * t + phase_h[i]);
    }
    return e;
  }
  /// Time derivative of at() (NED).
  [[nodiscard]] Vector3 rate(double t) const {
    Vector3 e = Vector3::Zero();
    for (std::size_t i = 0; i < w.size(); ++i) {
      e.x() += amp_n * w[i] * std::cos(w[i] * t + phase_n[i]);
      e.y() += amp_e * w[i] * std::cos(w[i] * t + phase_e[i]);
      e.z() += amp_h * w[i] * std::cos(w[i] * t + phase_h[i]);
    }
    return e;
  }
};

class TruthSim {
 public:
  explicit TruthSim(const EstimatorConfig& cfg, unsigned seed = 1)
      : m_(cfg.observer.mass), d_(cfg.observer.damping), cfg_(cfg), rng_(seed) {
    // WGS-84 radii at the origin (same formula as geodesy.cpp) for the inverse conversion.
    const double a = 6378137.0;
    const double e2 = 6.69437999014e-3;
    const double s = std::sin(cfg.origin_lat_rad);
    const double den = 1.0 - e2 * s * s;
    const double rn = a / std::sqrt(den);
    r_m_ = rn * (1.0 - e2) / den;
    r_e_ = rn * std::cos(cfg.origin_lat_rad);
  }

  Vector3 b_env_ned{Vector3::Zero()};  ///< constant environmental force (NED)
  Vector3 eta{Vector3::Zero()};
  Vector3 nu{Vector3::Zero()};
  Waves waves{};
  double pos_noise_m{0.3};
  double heading_noise_rad{0.0009};
  double t_s{0.0};

  /// Measured total motion (LF + WF) of the CO.
  [[nodiscard]] Vector3 total() const { return eta + waves.at(t_s); }

  /// Advances one control period with thrust tau (body). RK4 with 10 substeps.
  void advance(const Vector3& tau) {
    const int n = 10;
    const double h = kDt / n;
    for (int k = 0; k < n; ++k) {
      auto f = [&](const Vector3& e, const Vector3& v, Vector3& de, Vector3& dv) {
        const Matrix3 r = rotation_ned_from_body(e.z());
        de = r * v;
        dv = m_.inverse() * (tau + r.transpose() * b_env_ned - d_ * v);
      };
      Vector3 e1, v1, e2, v2, e3, v3, e4, v4;
      f(eta, nu, e1, v1);
      f(eta + 0.5 * h * e1, nu + 0.5 * h * v1, e2, v2);
      f(eta + 0.5 * h * e2, nu + 0.5 * h * v2, e3, v3);
      f(eta + h * e3, nu + h * v3, e4, v4);
      eta += h / 6.0 * (e1 + 2 * e2 + 2 * e3 + e4);
      nu += h / 6.0 * (v1 + 2 * v2 + 2 * v3 + v4);
    }
    t_s += kDt;
  }

  /// Sensor input for the present state (all references healthy and fresh).
  [[nodiscard]] EstimatorInput measure(const Vector3& thrust) {
    EstimatorInput in;
    in.now_ns = static_cast<TimeNs>(std::llround(t_s * 1e9));
    const Vector3 y = total();
    std::normal_distribution<double> np(0.0, pos_noise_m);
    std::normal_distribution<double> nh(0.0, heading_noise_rad);
    const double roll = 0.02 * std::sin(0.8 * t_s);  // rolling +-1.1 deg at wave frequency
    const double pitch = 0.01 * std::sin(0.9 * t_s + 1.0);
    in.attitude_valid = true;
    in.roll_rad = roll;
    in.pitch_rad = pitch;
    for (std::size_t k = 0; k < cfg_.position_count; ++k) {
      // Antenna position = CO + R_zyx r_b (horizontal part), inverse of lever_arm_correct.
      const Vector2 co{y.x() + np(rng_), y.y() + np(rng_)};
      const Vector2 ant =
          co + (co - lever_arm_correct(co, cfg_.lever_arm_m[k], roll, pitch, y.z()));
      in.position[k] = PositionFix{true, in.now_ns, cfg_.origin_lat_rad + ant.x() / r_m_,
                                   cfg_.origin_lon_rad + ant.y() / r_e_};
    }
    for (std::size_t k = 0; k < cfg_.heading_count; ++k) {
      in.heading[k] = HeadingMeasurement{true, in.now_ns, wrap_to_pi(y.z() + nh(rng_))};
    }
    in.rate_of_turn_valid = true;
    in.rate_of_turn_rad_s = nu.z();
    in.thrust = thrust;
    return in;
  }

  /// Raw (unfiltered) measurement of the CO for the no-filter comparison.
  [[nodiscard]] Vector3 raw_measurement() {
    std::normal_distribution<double> np(0.0, pos_noise_m);
    std::normal_distribution<double> nh(0.0, heading_noise_rad);
    const Vector3 y = total();
    return Vector3{y.x() + np(rng_), y.y() + np(rng_), y.z() + nh(rng_)};
  }

  [[nodiscard]] double r_meridian() const { return r_m_; }
  [[nodiscard]] double r_east() const { return r_e_; }

 private:
  Matrix3 m_;
  Matrix3 d_;
  EstimatorConfig cfg_;
  std::mt19937 rng_;
  double r_m_{0.0};
  double r_e_{0.0};
};

/// PD station keeping at the origin with bias feed-forward. eta, nu: what the controller sees.
inline Vector3 pd_control(const Matrix3& m, const Vector3& eta, const Vector3& nu,
                          const Vector3& bias_ned) {
  const double wn = 0.08;
  const double zeta = 0.9;
  const Matrix3 md = Matrix3(m.diagonal().asDiagonal());
  const Matrix3 kp = md * wn * wn;
  const Matrix3 kd = md * 2.0 * zeta * wn;
  const Matrix3 r = rotation_ned_from_body(eta.z());
  Vector3 e = eta;
  e.z() = wrap_to_pi(e.z());
  return -r.transpose() * (kp * e) - kd * nu - r.transpose() * bias_ned;
}

inline EstimatorConfig paper_config() {
  EstimatorConfig c;
  (void)vessel::default_vessel_estimator_config(c);
  return c;
}

}  // namespace dp::estimation::test
