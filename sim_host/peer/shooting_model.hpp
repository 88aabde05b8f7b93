// One multiple-shooting interval of the 3-DOF control model for the IPOPT peer, templated on
// the scalar (double for values, Jet2<9> for exact first and second derivatives):
//   eta_dot = R(psi) nu,   nu_dot = A nu + B u   (A = -M^-1 D, B = M^-1: exactly
//   firmware/control/control_model.hpp, ControlModel::nu_dot; the control model has no C(nu)),
// integrated by classical RK4 (`substeps` steps of h/substeps) with u held constant, together
// with the running cost l = 1/2 sum_i q_i e_i^2 + 1/2 sum_i r_i (u_i + o_i)^2 (e = eta -
// eta_target, o = input_cost_offset, zero or the feed-forward so that the thrust is weighed) as a
// seventh (quadrature) state, so the cost integral is RK4-accurate like the trajectory. Decision
// variables are scaled: x = state_scale .* z (state), u = input_scale .* v (input). Host code,
// header-only. O(substeps) per call.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

#include "firmware/control/frames.hpp"
#include "sim_host/peer/jet2.hpp"

namespace dp::peer {

struct ShootingModel {
  dp::Matrix3 drift{dp::Matrix3::Zero()};     ///< A = -M^-1 D
  dp::Matrix3 mass_inv{dp::Matrix3::Zero()};  ///< B = M^-1
  std::array<double, 6> state_scale{1.0, 1.0, 1.0,
                                    1.0, 1.0, 1.0};  ///< [m, m, rad, m/s, m/s, rad/s]
  dp::Vector3 input_scale{dp::Vector3::Ones()};      ///< [N, N, N m]
  dp::Vector3 eta_target{dp::Vector3::Zero()};       ///< [m, m, rad], heading unwrapped
  dp::Vector3 q_output{dp::Vector3::Zero()};         ///< running output weights
  dp::Vector3 r_input{dp::Vector3::Zero()};          ///< running input weights
  /// Added to u in the input cost only: the feed-forward mu_hat - tau_env_hat when the cost
  /// weighs the thrust tau = u + feed-forward (the common cost does) instead of u [N, N, N m].
  dp::Vector3 input_cost_offset{dp::Vector3::Zero()};
  double interval_s{1.0};  ///< h
  int substeps{1};

  /// Physical state derivative (6) and running cost for state x, input u.
  template <typename T>
  void derivative(const std::array<T, 6>& x, const std::array<T, 3>& u, std::array<T, 6>& dx,
                  T& dl) const {
    using std::cos;
    using std::sin;
    const T c = cos(x[2]);
    const T s = sin(x[2]);
    dx[0] = c * x[3] - s * x[4];
    dx[1] = s * x[3] + c * x[4];
    dx[2] = x[5];
    for (int i = 0; i < 3; ++i) {
      T acc = T(0.0);
      for (int j = 0; j < 3; ++j) {
        if (drift(i, j) != 0.0) {
          add_scaled(acc, drift(i, j), x[3U + static_cast<std::size_t>(j)]);
        }
        if (mass_inv(i, j) != 0.0) {
          add_scaled(acc, mass_inv(i, j), u[static_cast<std::size_t>(j)]);
        }
      }
      dx[3U + static_cast<std::size_t>(i)] = acc;
    }
    dl = T(0.0);
    for (std::size_t i = 0; i < 3; ++i) {
      const T e = x[i] - eta_target(static_cast<Eigen::Index>(i));
      add_scaled(dl, 0.5 * q_output(static_cast<Eigen::Index>(i)), e * e);
      const T w = u[i] + input_cost_offset(static_cast<Eigen::Index>(i));
      add_scaled(dl, 0.5 * r_input(static_cast<Eigen::Index>(i)), w * w);
    }
  }

  /// Scaled state z and scaled input v in; scaled state at the end of the interval and the
  /// interval's running cost out.
  template <typename T>
  void step(const std::array<T, 6>& z, const std::array<T, 3>& v, std::array<T, 6>& z_next,
            T& cost) const {
    std::array<T, 6> x{};
    for (std::size_t i = 0; i < 6; ++i) {
      x[i] = state_scale[i] * z[i];
    }
    std::array<T, 3> u{};
    for (std::size_t i = 0; i < 3; ++i) {
      u[i] = input_scale(static_cast<Eigen::Index>(i)) * v[i];
    }
    const double h = interval_s / static_cast<double>(substeps);
    cost = T(0.0);
    std::array<T, 6> k1{};
    std::array<T, 6> k2{};
    std::array<T, 6> k3{};
    std::array<T, 6> k4{};
    std::array<T, 6> tmp{};
    T l1;
    T l2;
    T l3;
    T l4;
    for (int s = 0; s < substeps; ++s) {
      derivative(x, u, k1, l1);
      for (std::size_t i = 0; i < 6; ++i) {
        tmp[i] = x[i];
        add_scaled(tmp[i], 0.5 * h, k1[i]);
      }
      derivative(tmp, u, k2, l2);
      for (std::size_t i = 0; i < 6; ++i) {
        tmp[i] = x[i];
        add_scaled(tmp[i], 0.5 * h, k2[i]);
      }
      derivative(tmp, u, k3, l3);
      for (std::size_t i = 0; i < 6; ++i) {
        tmp[i] = x[i];
        add_scaled(tmp[i], h, k3[i]);
      }
      derivative(tmp, u, k4, l4);
      for (std::size_t i = 0; i < 6; ++i) {
        add_scaled(x[i], h / 6.0, k1[i]);
        add_scaled(x[i], h / 3.0, k2[i]);
        add_scaled(x[i], h / 3.0, k3[i]);
        add_scaled(x[i], h / 6.0, k4[i]);
      }
      add_scaled(cost, h / 6.0, l1);
      add_scaled(cost, h / 3.0, l2);
      add_scaled(cost, h / 3.0, l3);
      add_scaled(cost, h / 6.0, l4);
    }
    for (std::size_t i = 0; i < 6; ++i) {
      z_next[i] = x[i] * (1.0 / state_scale[i]);
    }
  }
};

}  // namespace dp::peer
