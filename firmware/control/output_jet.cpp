#include "firmware/control/output_jet.hpp"

#include "firmware/control/taylor_weights.hpp"

namespace dp::control {

template <int N>
void compute_output_jet(const ControlModel& model, const Vector3& eta, const Vector3& nu,
                        OutputJet<N>& jet) noexcept {
  const Matrix3& a_mat = model.drift();
  const Matrix3& b_mat = model.mass_inv();
  const Matrix3 rot = rotation_ned_from_body(eta.z());
  const double r = nu.z();
  const Vector3 a0 = a_mat * nu;               // nu_dot with u = 0
  const double r_dot0 = a0.z();                // e3^T a0
  const Eigen::RowVector3d b3 = b_mat.row(2);  // d r_dot / d u
  const Vector3 s_nu = skew_z(nu);
  const Vector3 s2_nu = skew_z(s_nu);
  const Vector3 s_a0 = skew_z(a0);
  const Matrix3 s_b = skew_z(b_mat);
  const Matrix3 ab = a_mat * b_mat;

  jet.free.col(0) = eta;
  jet.free.col(1) = rot * nu;
  jet.linear[0].setZero();
  jet.linear[1].setZero();

  // y^(2)
  jet.free.col(2) = rot * (r * s_nu + a0);
  jet.linear[2] = rot * b_mat;

  if constexpr (N >= 3) {
    const Vector3 aa0 = a_mat * a0;
    jet.free.col(3) = rot * (r * r * s2_nu + 2.0 * r * s_a0 + r_dot0 * s_nu + aa0);
    jet.linear[3] = rot * (2.0 * r * s_b + s_nu * b3 + ab);
    if constexpr (N >= 4) {
      const double r_ddot0 = aa0.z();
      const Matrix3 s2_b = skew_z(s_b);
      const Eigen::RowVector3d ab3 = ab.row(2);
      jet.free.col(4) =
          rot * (-r * r * r * s_nu + 3.0 * r * r * skew_z(s_a0) + 3.0 * r * r_dot0 * s2_nu +
                 3.0 * r_dot0 * s_a0 + 3.0 * r * skew_z(aa0) + r_ddot0 * s_nu + a_mat * aa0);
      jet.linear[4] = rot * (3.0 * r * r * s2_b + 3.0 * r * s2_nu * b3 + 3.0 * r_dot0 * s_b +
                             3.0 * s_a0 * b3 + 3.0 * r * skew_z(ab) + s_nu * ab3 + a_mat * ab);
      jet.quad_rsb = rot * s_b;
      jet.quad_b3 = b3;
    }
  }
}

template <int N>
Vector3 predict_output(const OutputJet<N>& jet, const Vector3& u, double zeta_s) noexcept {
  const Eigen::Matrix<double, N + 1, 1> xi = taylor_basis<N>(zeta_s);
  Vector3 y = jet.free * xi;
  for (int j = 2; j <= N; ++j) {
    y += xi(j) * (jet.linear[static_cast<std::size_t>(j)] * u);
  }
  if constexpr (N >= 4) {
    y += xi(4) * 3.0 * jet.quad_b3.dot(u) * (jet.quad_rsb * u);
  }
  return y;
}

template void compute_output_jet<2>(const ControlModel&, const Vector3&, const Vector3&,
                                    OutputJet<2>&) noexcept;
template void compute_output_jet<3>(const ControlModel&, const Vector3&, const Vector3&,
                                    OutputJet<3>&) noexcept;
template void compute_output_jet<4>(const ControlModel&, const Vector3&, const Vector3&,
                                    OutputJet<4>&) noexcept;
template Vector3 predict_output<2>(const OutputJet<2>&, const Vector3&, double) noexcept;
template Vector3 predict_output<3>(const OutputJet<3>&, const Vector3&, double) noexcept;
template Vector3 predict_output<4>(const OutputJet<4>&, const Vector3&, double) noexcept;

}  // namespace dp::control
