#include "firmware/control/stability.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace dp::control {
namespace {

constexpr double kMuchLessRatio = 0.1;  // reading of "<<" in (53), (65)

using State6 = Eigen::Matrix<double, 6, 1>;

template <int N>
bool closed_loop_field(const NmpcController<N>& ctl, const Vector3& eta_d, const State6& x,
                       State6& x_dot) {
  ControllerInput in;
  in.eta = x.head<3>();
  in.nu = x.tail<3>();
  in.eta_d = eta_d;
  Vector3 u;
  if (ctl.paper_law(in, u) != Status::kOk) {
    return false;
  }
  x_dot.head<3>() = rotation_ned_from_body(in.eta.z()) * in.nu;
  x_dot.tail<3>() = ctl.model().nu_dot(in.nu, u);
  return true;
}

}  // namespace

template <int N>
Status analyse_theorems(const TaylorWeights<N>& weights, double horizon_s, double lambda3,
                        double sigma1, double sigma2, TheoremAnalysis& out) noexcept {
  if (!(horizon_s > 0.0) || !(lambda3 >= 0.0) || !(sigma1 > 0.0) || !(sigma2 > 0.0) ||
      !std::isfinite(horizon_s) || !std::isfinite(lambda3) || !std::isfinite(sigma1) ||
      !std::isfinite(sigma2) || !all_finite(weights)) {
    return Status::kInvalidArgument;
  }
  TheoremAnalysis res;
  const double m_rr = weights(2, 2);
  res.a1 << 0.0, 1.0, -weights(2, 0) / m_rr, -weights(2, 1) / m_rr;  // eq. (54)
  const Eigen::EigenSolver<Eigen::Matrix2d> es1(res.a1, false);
  res.a1_eigenvalues = es1.eigenvalues();
  res.a1_max_real = res.a1_eigenvalues.real().maxCoeff();
  res.condition55 = res.a1_max_real < 0.0;
  res.condition53_lambda3_ratio = lambda3 * horizon_s / (sigma1 * sigma1) / m_rr;
  res.condition53_horizon_ratio = horizon_s / (sigma1 * sigma1) / m_rr;  // T^(r-2), r = 3
  res.condition53 = res.condition53_lambda3_ratio < kMuchLessRatio &&
                    res.condition53_horizon_ratio < kMuchLessRatio;
  if constexpr (N >= 3) {
    const double m_r1 = weights(3, 3);
    res.has_a2 = true;
    res.a2 << 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, -weights(3, 0) / m_r1, -weights(3, 1) / m_r1,
        -weights(3, 2) / m_r1;  // eq. (66)
    const Eigen::EigenSolver<Matrix3> es2(res.a2, false);
    res.a2_eigenvalues = es2.eigenvalues();
    res.a2_max_real = res.a2_eigenvalues.real().maxCoeff();
    res.condition67 = res.a2_max_real < 0.0;
    res.condition65_lambda3_ratio = lambda3 * horizon_s / (sigma2 * sigma2) / m_r1;
    res.condition65_horizon_ratio = horizon_s * horizon_s / (sigma2 * sigma2) / m_r1;
    res.condition65 = res.condition65_lambda3_ratio < kMuchLessRatio &&
                      res.condition65_horizon_ratio < kMuchLessRatio;
  }
  out = res;
  return Status::kOk;
}

template <int N>
Status linearise_closed_loop(const NmpcController<N>& controller, const Vector3& eta_d,
                             ClosedLoopLinearisation& out) noexcept {
  if (!controller.enabled()) {
    return Status::kNotInitialised;
  }
  if (!all_finite(eta_d)) {
    return Status::kNotFinite;
  }
  State6 x0;
  x0.head<3>() = eta_d;
  x0.tail<3>().setZero();
  ClosedLoopLinearisation res;
  for (int i = 0; i < 6; ++i) {
    // Steps sized for positions of O(100 m) and velocities of O(1 m/s); the law is smooth.
    const double h = (i < 3) ? 1e-5 * std::max(1.0, std::abs(x0(i))) : 1e-6;
    State6 xp = x0;
    State6 xm = x0;
    xp(i) += h;
    xm(i) -= h;
    State6 fp;
    State6 fm;
    if (!closed_loop_field(controller, eta_d, xp, fp) ||
        !closed_loop_field(controller, eta_d, xm, fm)) {
      return Status::kNotFinite;
    }
    res.jacobian.col(i) = (fp - fm) / (2.0 * h);
  }
  const Eigen::EigenSolver<Eigen::Matrix<double, 6, 6>> es(res.jacobian, false);
  if (es.info() != Eigen::Success) {
    return Status::kNotFinite;
  }
  res.eigenvalues = es.eigenvalues();
  res.max_real = res.eigenvalues.real().maxCoeff();
  out = res;
  return Status::kOk;
}

template Status analyse_theorems<2>(const TaylorWeights<2>&, double, double, double, double,
                                    TheoremAnalysis&) noexcept;
template Status analyse_theorems<3>(const TaylorWeights<3>&, double, double, double, double,
                                    TheoremAnalysis&) noexcept;
template Status analyse_theorems<4>(const TaylorWeights<4>&, double, double, double, double,
                                    TheoremAnalysis&) noexcept;
template Status linearise_closed_loop<2>(const NmpcController<2>&, const Vector3&,
                                         ClosedLoopLinearisation&) noexcept;
template Status linearise_closed_loop<3>(const NmpcController<3>&, const Vector3&,
                                         ClosedLoopLinearisation&) noexcept;
template Status linearise_closed_loop<4>(const NmpcController<4>&, const Vector3&,
                                         ClosedLoopLinearisation&) noexcept;

}  // namespace dp::control
