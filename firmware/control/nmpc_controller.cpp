#include "firmware/control/nmpc_controller.hpp"

#include <Eigen/Cholesky>
#include <cmath>

namespace dp::control {
namespace {

bool finite(double v) noexcept {
  return std::isfinite(v);
}

bool params_valid(const NmpcParams& p) noexcept {
  return finite(p.horizon_s) && p.horizon_s > 0.0 && finite(p.lambda1) && p.lambda1 >= 0.0 &&
         finite(p.lambda2) && p.lambda2 > 0.0 && finite(p.lambda3) && p.lambda3 >= 0.0 &&
         all_finite(p.output_weight) && (p.output_weight.array() > 0.0).all() &&
         all_finite(p.axis_horizon_s) && (p.axis_horizon_s.array() >= 0.0).all() &&
         (p.mode == NmpcMode::kPaper || p.mode == NmpcMode::kConstrained);
}

bool limits_valid(const ThrustLimits& l) noexcept {
  return all_finite(l.max_abs) && (l.max_abs.array() > 0.0).all();
}

bool input_finite(const ControllerInput& in) noexcept {
  return all_finite(in.eta) && all_finite(in.nu) && all_finite(in.eta_d) && all_finite(in.mu_hat) &&
         all_finite(in.tau_env_hat);
}

void zero_output(ControllerOutput& out) noexcept {
  out.tau.setZero();
  out.u_law.setZero();
  out.saturated = false;
}

}  // namespace

template <int N>
Status NmpcController<N>::configure(const ControlModel& model, const NmpcParams& params,
                                    const ThrustLimits& limits) noexcept {
  if (!model.valid() || !params_valid(params) || !limits_valid(limits)) {
    counters_.rejected_params.increment();
    return Status::kInvalidArgument;
  }
  const TaylorWeights<N> w = taylor_weights<N>(params.horizon_s, params.lambda1, params.lambda2);
  std::array<TaylorWeights<N>, 3> aw{};
  bool finite_weights = all_finite(w);  // e.g. T so large that T^(2N+1) overflows
  for (std::size_t k = 0; k < 3U; ++k) {
    const double t_k = params.axis_horizon_s(static_cast<Eigen::Index>(k));
    aw[k] = t_k > 0.0 ? taylor_weights<N>(t_k, params.lambda1, params.lambda2) : w;
    finite_weights = finite_weights && all_finite(aw[k]);
  }
  if (!finite_weights) {
    counters_.rejected_params.increment();
    return Status::kInvalidArgument;
  }
  model_ = model;
  params_ = params;
  limits_ = limits;
  weights_ = w;
  axis_weights_ = aw;
  enabled_ = true;
  return Status::kOk;
}

template <int N>
void NmpcController<N>::error_matrix(const ControllerInput& in, const OutputJet<N>& jet,
                                     Eigen::Matrix<double, 3, N + 1>& err) const noexcept {
  err = jet.free;  // y_d^(j) = 0 for j >= 1: setpoint constant over the horizon
  err(0, 0) = in.eta.x() - in.eta_d.x();
  err(1, 0) = in.eta.y() - in.eta_d.y();
  err(2, 0) = wrap_to_pi(in.eta.z() - in.eta_d.z());
}

template <int N>
void NmpcController<N>::build_cost(const ControllerInput& in, NmpcCostTerms& terms) const noexcept {
  OutputJet<N> jet;
  compute_output_jet<N>(model_, in.eta, in.nu, jet);
  Eigen::Matrix<double, 3, N + 1> err;
  error_matrix(in, jet, err);
  const Vector3& w = params_.output_weight;

  terms.hessian = (params_.lambda3 * params_.horizon_s) * Matrix3::Identity();
  terms.gradient.setZero();
  terms.constant = 0.0;
  for (int i = 2; i <= N; ++i) {
    // K_i = sum_j diag_k(w_k M^(k)_ij) L_j (rows 0, 1 of q_{.,1} vanish, eq. 43); row k of
    // the error terms is weighted with its own output's M^(k).
    Matrix3 k_i = Matrix3::Zero();
    Vector3 e_i = Vector3::Zero();
    for (Eigen::Index k = 0; k < 3; ++k) {
      const TaylorWeights<N>& m = axis_weights_[static_cast<std::size_t>(k)];
      for (int j = 2; j <= N; ++j) {
        k_i.row(k) += (w(k) * m(i, j)) * jet.linear[static_cast<std::size_t>(j)].row(k);
      }
      e_i(k) = w(k) * err.row(k).dot(m.col(i));
    }
    const Matrix3& l_i = jet.linear[static_cast<std::size_t>(i)];
    terms.hessian.noalias() += l_i.transpose() * k_i;
    terms.gradient.noalias() += l_i.transpose() * e_i;
  }
  terms.hessian = 0.5 * (terms.hessian + terms.hessian.transpose()).eval();  // rounding symmetry
  for (Eigen::Index k = 0; k < 3; ++k) {
    const TaylorWeights<N>& m = axis_weights_[static_cast<std::size_t>(k)];
    terms.constant += 0.5 * w(k) * (err.row(k) * m * err.row(k).transpose())(0, 0);
  }
}

template <int N>
Status NmpcController<N>::cost_terms(const ControllerInput& in,
                                     NmpcCostTerms& terms) const noexcept {
  if (!enabled_) {
    return Status::kNotInitialised;
  }
  if (!input_finite(in)) {
    return Status::kNotFinite;
  }
  build_cost(in, terms);
  return Status::kOk;
}

template <int N>
Status NmpcController<N>::paper_law(const ControllerInput& in, Vector3& u) const noexcept {
  NmpcCostTerms terms;
  const Status s = cost_terms(in, terms);
  if (s != Status::kOk) {
    return s;
  }
  // Eq. (48): u = -(q1^T M q1 + M_bar)^-1 q1^T M (q0 - chi_d); H is SPD (L_2 = R M^-1 has full
  // rank and lambda2 > 0), so Cholesky applies.
  const Eigen::LLT<Matrix3> llt(terms.hessian);
  if (llt.info() != Eigen::Success) {
    return Status::kNotFinite;
  }
  const Vector3 sol = -llt.solve(terms.gradient);
  if (!all_finite(sol)) {
    return Status::kNotFinite;
  }
  u = sol;
  return Status::kOk;
}

template <int N>
double NmpcController<N>::approximated_cost(const ControllerInput& in,
                                            const Vector3& u) const noexcept {
  OutputJet<N> jet;
  compute_output_jet<N>(model_, in.eta, in.nu, jet);
  Eigen::Matrix<double, 3, N + 1> chi_err;
  error_matrix(in, jet, chi_err);
  for (int j = 2; j <= N; ++j) {
    chi_err.col(j) += jet.linear[static_cast<std::size_t>(j)] * u;  // eq. (45)
  }
  double cost = 0.5 * params_.lambda3 * params_.horizon_s * u.squaredNorm();
  for (int k = 0; k < 3; ++k) {
    const Eigen::Matrix<double, 1, N + 1> row = chi_err.row(k);
    const TaylorWeights<N>& m = axis_weights_[static_cast<std::size_t>(k)];
    cost += 0.5 * params_.output_weight(k) * (row * m * row.transpose())(0, 0);
  }
  return cost;
}

template <int N>
Status NmpcController<N>::step(const ControllerInput& in, double /*dt_s*/,
                               ControllerOutput& out) noexcept {
  zero_output(out);
  if (!enabled_) {
    counters_.not_initialised.increment();
    return Status::kNotInitialised;
  }
  if (!input_finite(in)) {
    counters_.non_finite_input.increment();
    return Status::kNotFinite;
  }
  NmpcCostTerms terms;
  build_cost(in, terms);
  const Vector3 feed_forward = in.mu_hat - in.tau_env_hat;  // eq. (49)
  Vector3 u;
  bool constrained_active = false;
  if (params_.mode == NmpcMode::kConstrained) {
    // The box applies to tau = u + feed_forward.
    BoxQp3Result qp;
    if (solve_box_qp3(terms.hessian, terms.gradient, -limits_.max_abs - feed_forward,
                      limits_.max_abs - feed_forward, qp) != Status::kOk) {
      counters_.numerical_failure.increment();
      return Status::kNotFinite;
    }
    u = qp.u;
    constrained_active = qp.active_mask != 0;
  } else {
    const Eigen::LLT<Matrix3> llt(terms.hessian);
    if (llt.info() != Eigen::Success) {
      counters_.numerical_failure.increment();
      return Status::kNotFinite;
    }
    u = -llt.solve(terms.gradient);  // eq. (48)
  }
  const Vector3 tau = u + feed_forward;
  if (!all_finite(tau)) {
    counters_.numerical_failure.increment();
    return Status::kNotFinite;
  }
  const Vector3 clipped = tau.cwiseMax(-limits_.max_abs).cwiseMin(limits_.max_abs);
  out.u_law = u;
  out.tau = clipped;
  out.saturated = constrained_active || (clipped.array() != tau.array()).any();
  if (out.saturated) {
    counters_.saturated_steps.increment();
  }
  return Status::kOk;
}

template class NmpcController<2>;
template class NmpcController<3>;
template class NmpcController<4>;

}  // namespace dp::control
