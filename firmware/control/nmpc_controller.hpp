// The paper's analytic NMPC (Wang et al. 2016, Sec. 3, eqs. 20-49) for the 3-DOF control model,
// plus a constraint-aware variant.
//
// Cost (eq. 20, with the typo fixed: the integrand uses e(t+zeta)), per-output weights w:
//   J = 1/2 lambda1 e(T)^T W e(T) + 1/2 int_0^T [lambda2 e^T W e + lambda3 u^T u] dzeta,
// e = y_hat - y_d, y_d held constant, u held constant (eq. 24). The paper has W = I and one T;
// with per-output horizons (NmpcParams::axis_horizon_s) output k's terms run to its own T_k,
// i.e. M^(1) becomes M^(1)(T_k) per output (block k of eq. 33's diag(M^(1), M^(2), M^(3))).
// With the order-N Taylor prediction (eq. 27) and the closed-form M^(1) (eq. 33) this becomes
//   J(u) = 1/2 sum_k w_k (chi_k - chi_dk)^T M^(1) (chi_k - chi_dk) + 1/2 lambda3 T u^T u (eq. 32),
// chi = q0 + q1 u (eq. 45; the u^2 term of y^(4) is dropped as in eq. 44 — for N <= 3 there is
// none, so the N = 3 law is exact in u). Hence J(u) = 1/2 u^T H u + g^T u + c with
//   H = sum_{i,j>=2} M_ij L_i^T W L_j + lambda3 T I,   g = sum_{i>=2} L_i^T W (sum_j M_ij E_j),
// L_j = d y^(j)/du, E_j the u-free part of y^(j) - y_d^(j) (E_0: position and wrapped heading
// error in (-pi, pi]).
//   Paper mode:       u = -H^-1 g (eqs. 46-48), tau = u + mu_hat - tau_env_hat (eq. 49),
//                     then each axis clipped to the Table 3 limits.
//   Constrained mode: u = argmin J(u) s.t. |u + mu_hat - tau_env_hat| <= limits (box QP, exact
//                     27-face enumeration, box_qp3.hpp); then eq. (49).
// Frames and units: frames.hpp. u and tau are body-frame generalised forces [N, N, N m].
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/control/box_qp3.hpp"
#include "firmware/control/control_model.hpp"
#include "firmware/control/controller.hpp"
#include "firmware/control/output_jet.hpp"
#include "firmware/control/taylor_weights.hpp"
#include "hal/base/event_counter.hpp"

namespace dp::control {

enum class NmpcMode : std::uint8_t {
  kPaper,        ///< eq. (48) clipped axis by axis, as the paper
  kConstrained,  ///< exact minimiser of the approximated cost inside the thrust box
};

struct NmpcParams {
  double horizon_s{0.0};  ///< T (s), > 0
  double lambda1{0.0};    ///< terminal weight, >= 0
  double lambda2{0.0};    ///< integral weight (1/s), > 0
  double lambda3{0.0};    ///< input weight (per N^2 s), >= 0
  /// Per-output weights (x, y, psi) multiplying the error terms, > 0. The paper uses (1, 1, 1),
  /// i.e. 1 m of position error weighs like 1 rad of heading error.
  Vector3 output_weight{Vector3::Ones()};
  /// Per-output horizons (x, y, psi), s: output k's error terms use M^(1) of its own T_k, so
  /// each axis gets its own bandwidth (roughly omega_n = sqrt(2) / T_k for the N = 3 law on a
  /// lightly damped axis). 0 = horizon_s (the paper: one T for all outputs). >= 0, finite.
  Vector3 axis_horizon_s{Vector3::Zero()};
  NmpcMode mode{NmpcMode::kPaper};
};

/// Quadratic form of the approximated cost in u: J(u) = 1/2 u^T H u + g^T u + c.
struct NmpcCostTerms {
  Matrix3 hessian{Matrix3::Zero()};
  Vector3 gradient{Vector3::Zero()};
  double constant{0.0};
};

struct NmpcCounters {
  EventCounter rejected_params;    ///< configure() refused a parameter set
  EventCounter not_initialised;    ///< step() while disabled (zero demand)
  EventCounter non_finite_input;   ///< step() with a NaN/inf input (zero demand)
  EventCounter numerical_failure;  ///< law produced a non-finite or unsolvable result (zero demand)
  EventCounter saturated_steps;    ///< steps where a thrust limit was active
};

template <int N = 3>
class NmpcController final : public Controller {
  static_assert(N >= 2 && N <= 4, "Taylor order N must be 2, 3 or 4");

 public:
  /// Validates (model valid; T > 0, lambda2 > 0, lambda1, lambda3 >= 0, weights > 0, limits > 0,
  /// all finite) and computes M^(1) once (eq. 33). An invalid set is refused with
  /// kInvalidArgument, counted, and changes nothing (a never-configured controller stays
  /// disabled). O(N^2).
  [[nodiscard]] Status configure(const ControlModel& model, const NmpcParams& params,
                                 const ThrustLimits& limits) noexcept;

  /// One step (dt_s unused: the law is static in the state). Constant time: the jet
  /// (O(N) 3x3 products), H and g (O(N^2) 3x3 products), a 3x3 Cholesky solve (paper) or the
  /// 27-face box QP (constrained). Never outputs NaN: errors give a zero demand and a status.
  [[nodiscard]] Status step(const ControllerInput& in, double dt_s,
                            ControllerOutput& out) noexcept override;

  /// H, g, c of the approximated cost at the input state. Same cost as the core of step().
  [[nodiscard]] Status cost_terms(const ControllerInput& in, NmpcCostTerms& terms) const noexcept;

  /// The unconstrained law u of eq. (48) (no feed-forward, no saturation). O(N^2).
  [[nodiscard]] Status paper_law(const ControllerInput& in, Vector3& u) const noexcept;

  /// The approximated cost of eq. (32) evaluated directly from chi(u) = q0 + q1 u (eq. 45),
  /// independent of H and g; used to check the law is its minimiser. O(N^2).
  [[nodiscard]] double approximated_cost(const ControllerInput& in,
                                         const Vector3& u) const noexcept;

  [[nodiscard]] bool enabled() const noexcept { return enabled_; }
  [[nodiscard]] const NmpcParams& params() const noexcept { return params_; }
  /// M^(1) of horizon_s (eq. 33). O(1).
  [[nodiscard]] const TaylorWeights<N>& weights() const noexcept { return weights_; }
  /// M^(1) of output k's horizon (axis_horizon_s, or horizon_s). k < 3. O(1).
  [[nodiscard]] const TaylorWeights<N>& axis_weights(std::size_t k) const noexcept {
    return axis_weights_[k];
  }
  [[nodiscard]] const ThrustLimits& limits() const noexcept { return limits_; }
  [[nodiscard]] const ControlModel& model() const noexcept { return model_; }
  [[nodiscard]] const NmpcCounters& counters() const noexcept { return counters_; }

 private:
  // E (3 x (N+1)): u-free output derivative errors; column 0 has the wrapped heading error.
  void error_matrix(const ControllerInput& in, const OutputJet<N>& jet,
                    Eigen::Matrix<double, 3, N + 1>& err) const noexcept;
  void build_cost(const ControllerInput& in, NmpcCostTerms& terms) const noexcept;

  ControlModel model_{};
  NmpcParams params_{};
  ThrustLimits limits_{};
  TaylorWeights<N> weights_{TaylorWeights<N>::Zero()};
  std::array<TaylorWeights<N>, 3> axis_weights_{};
  NmpcCounters counters_{};
  bool enabled_{false};
};

extern template class NmpcController<2>;
extern template class NmpcController<3>;
extern template class NmpcController<4>;

}  // namespace dp::control
