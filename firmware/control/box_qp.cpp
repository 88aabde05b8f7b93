#include "firmware/control/box_qp.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <array>
#include <limits>

namespace dp::control {
namespace {

enum class Face : std::uint8_t { kFree, kLower, kUpper };

double quadratic_cost(const Matrix3& h, const Vector3& g, const Vector3& u) noexcept {
  return 0.5 * u.dot(h * u) + g.dot(u);
}

// Solves the free block H_FF u_F = rhs_F for |F| = 1, 2 or 3 by Cramer's rule (H_FF is a
// principal submatrix of an SPD matrix, hence SPD). Returns false if numerically singular.
bool solve_free_block(const Matrix3& h, const Vector3& rhs, const std::array<int, 3>& free_idx,
                      int n_free, Vector3& u) noexcept {
  if (n_free == 1) {
    const int i = free_idx[0];
    if (!(h(i, i) > 0.0)) {
      return false;
    }
    u(i) = rhs(i) / h(i, i);
    return true;
  }
  if (n_free == 2) {
    const int i = free_idx[0];
    const int j = free_idx[1];
    const double det = h(i, i) * h(j, j) - h(i, j) * h(j, i);
    if (!(det > 0.0)) {
      return false;
    }
    u(i) = (rhs(i) * h(j, j) - h(i, j) * rhs(j)) / det;
    u(j) = (h(i, i) * rhs(j) - h(j, i) * rhs(i)) / det;
    return true;
  }
  const double det = h.determinant();
  if (!(det > 0.0)) {
    return false;
  }
  // Adjugate solve; full 3x3 because all variables are free.
  u = h.inverse() * rhs;
  return true;
}

}  // namespace

Status solve_box_qp3(const Matrix3& hessian, const Vector3& gradient, const Vector3& lower,
                     const Vector3& upper, BoxQpResult& result) noexcept {
  if (!all_finite(hessian) || !all_finite(gradient) || !all_finite(lower) || !all_finite(upper) ||
      (lower.array() > upper.array()).any()) {
    return Status::kInvalidArgument;
  }
  if (Eigen::LLT<Matrix3>(0.5 * (hessian + hessian.transpose())).info() != Eigen::Success) {
    return Status::kInvalidArgument;  // not convex: enumeration would not be exact
  }
  // Relative feasibility tolerance: a free variable may exceed its bound by rounding only.
  const Vector3 tol = 1e-12 * (upper - lower).cwiseAbs().cwiseMax(1.0);
  double best_cost = std::numeric_limits<double>::infinity();
  BoxQpResult best{};
  bool found = false;
  for (int code = 0; code < 27; ++code) {
    std::array<Face, 3> face{};
    int rest = code;
    for (auto& f : face) {
      f = static_cast<Face>(rest % 3);
      rest /= 3;
    }
    Vector3 u = Vector3::Zero();
    std::array<int, 3> free_idx{};
    int n_free = 0;
    std::uint8_t mask = 0;
    for (int i = 0; i < 3; ++i) {
      const Face f = face[static_cast<std::size_t>(i)];
      if (f == Face::kFree) {
        free_idx[static_cast<std::size_t>(n_free)] = i;
        ++n_free;
      } else {
        u(i) = (f == Face::kLower) ? lower(i) : upper(i);
        mask = static_cast<std::uint8_t>(mask | (1U << static_cast<unsigned>(i)));
      }
    }
    if (n_free > 0) {
      // Stationarity on the face: H_FF u_F = -(g_F + H_FC u_C); u has zeros in F here.
      const Vector3 rhs = -(gradient + hessian * u);
      if (!solve_free_block(hessian, rhs, free_idx, n_free, u)) {
        continue;
      }
      bool feasible = true;
      for (int k = 0; k < n_free; ++k) {
        const int i = free_idx[static_cast<std::size_t>(k)];
        if (u(i) < lower(i) - tol(i) || u(i) > upper(i) + tol(i)) {
          feasible = false;
        }
      }
      if (!feasible) {
        continue;
      }
      u = u.cwiseMax(lower).cwiseMin(upper);
    }
    if (code == 0) {
      // All free and feasible: the unconstrained minimiser is the global one.
      result.u = u;
      result.cost = quadratic_cost(hessian, gradient, u);
      result.active_mask = 0;
      return Status::kOk;
    }
    const double cost = quadratic_cost(hessian, gradient, u);
    if (cost < best_cost) {
      best_cost = cost;
      best.u = u;
      best.cost = cost;
      best.active_mask = mask;
      found = true;
    }
  }
  if (!found) {
    return Status::kInvalidArgument;  // H not positive definite
  }
  result = best;
  return Status::kOk;
}

}  // namespace dp::control
