#include "firmware/control/control_model.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace dp::control {

Status ControlModel::init(const Matrix3& mass, const Matrix3& damping) noexcept {
  if (!all_finite(mass) || !all_finite(damping)) {
    return Status::kInvalidArgument;
  }
  // x^T M x depends only on the symmetric part; it is positive definite iff its Cholesky
  // factorisation exists. Positive definite also implies M is invertible.
  const Matrix3 sym = 0.5 * (mass + mass.transpose());
  const Eigen::LLT<Matrix3> llt(sym);
  if (llt.info() != Eigen::Success) {
    return Status::kInvalidArgument;
  }
  const double min_pivot = llt.matrixLLT().diagonal().minCoeff();
  const double max_pivot = llt.matrixLLT().diagonal().maxCoeff();
  if (!(min_pivot > 1e-12 * max_pivot)) {  // numerically singular
    return Status::kInvalidArgument;
  }
  Matrix3 inv;
  bool invertible = false;
  mass.computeInverseWithCheck(inv, invertible);
  if (!invertible || !all_finite(inv)) {
    return Status::kInvalidArgument;
  }
  mass_ = mass;
  damping_ = damping;
  mass_inv_ = inv;
  drift_ = -inv * damping;
  valid_ = true;
  return Status::kOk;
}

}  // namespace dp::control
