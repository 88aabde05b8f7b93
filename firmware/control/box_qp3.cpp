#include "firmware/control/box_qp3.hpp"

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
                     const Vector3& upper, BoxQp3Result& result) noexcept {
  if (!all_finite(hessian) || !all_finite(gradient) || !all_finite(lower) || !all_finite(upper) ||
      (lower.array() > upper.array()).any()) {
    return Status::kInvalidArgument;
  }
  if (Eigen::LLT<Matrix3>(0.5 * (hessian + hessian.transpose())).info() != Eigen::Success) {
    return Status::kInvalidArgument;  // not convex: enumeration would not be exact
  }
  // Relative feasibility tolerance: a free variable may exceed its bound by rounding only.
  const Vector3 tol = 1e-12 * (upper - lower).cwiseAbs().cwiseMax(1.0);

  // The minimiser on one face (each variable free, at its lower or at its upper bound): false if
  // the free block is singular or the free variables leave the box.
  auto on_face = [&](const std::array<Face, 3>& face, Vector3& u, std::uint8_t& mask) noexcept {
    u.setZero();
    std::array<int, 3> free_idx{};
    int n_free = 0;
    mask = 0;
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
    if (n_free == 0) {
      return true;
    }
    // Stationarity on the face: H_FF u_F = -(g_F + H_FC u_C); u has zeros in F here.
    const Vector3 rhs = -(gradient + hessian * u);
    if (!solve_free_block(hessian, rhs, free_idx, n_free, u)) {
      return false;
    }
    for (int k = 0; k < n_free; ++k) {
      const int i = free_idx[static_cast<std::size_t>(k)];
      if (u(i) < lower(i) - tol(i) || u(i) > upper(i) + tol(i)) {
        return false;
      }
    }
    u = u.cwiseMax(lower).cwiseMin(upper);
    return true;
  };
  // KKT at a feasible face point: the cost's slope q = H u + g must not point into the box at a
  // bound (q_i >= 0 at a lower bound, <= 0 at an upper one). For a strictly convex quadratic a
  // KKT point is the unique minimiser, so the search may stop there (a rounding-level miss only
  // sends it on to the full enumeration, which is exact by itself).
  auto kkt = [&](const std::array<Face, 3>& face, const Vector3& u) noexcept {
    const Vector3 q = hessian * u + gradient;
    // Rounding scale per component (rows mix N and N m): the magnitudes that q sums.
    const Vector3 eps = 1e-9 * (gradient.cwiseAbs() + hessian.cwiseAbs() * u.cwiseAbs()) +
                        Vector3::Constant(1e-300);
    for (int i = 0; i < 3; ++i) {
      const Face f = face[static_cast<std::size_t>(i)];
      if ((f == Face::kLower && q(i) < -eps(i)) || (f == Face::kUpper && q(i) > eps(i))) {
        return false;
      }
    }
    return true;
  };
  auto done = [&](const Vector3& u, std::uint8_t mask) noexcept {
    result.u = u;
    result.cost = quadratic_cost(hessian, gradient, u);
    result.active_mask = mask;
    return Status::kOk;
  };

  // 1. All free: the unconstrained minimiser, if it is inside the box, is the global one.
  Vector3 u = Vector3::Zero();
  std::uint8_t mask = 0;
  const std::array<Face, 3> all_free{Face::kFree, Face::kFree, Face::kFree};
  std::array<Face, 3> guess = all_free;
  {
    std::array<int, 3> idx{0, 1, 2};
    Vector3 u0 = Vector3::Zero();
    if (solve_free_block(hessian, -gradient, idx, 3, u0)) {
      bool inside = true;
      for (int i = 0; i < 3; ++i) {
        if (u0(i) < lower(i) - tol(i)) {
          guess[static_cast<std::size_t>(i)] = Face::kLower;
          inside = false;
        } else if (u0(i) > upper(i) + tol(i)) {
          guess[static_cast<std::size_t>(i)] = Face::kUpper;
          inside = false;
        }
      }
      if (inside) {
        return done(u0.cwiseMax(lower).cwiseMin(upper), 0U);
      }
    }
  }
  // 2. The face the unconstrained minimiser points at (its violated bounds): the usual case of
  //    a demand beyond one or two limits, one small solve.
  if (on_face(guess, u, mask) && kkt(guess, u)) {
    return done(u, mask);
  }
  // 3. Every face, stopping at a KKT point; otherwise the feasible candidate of least cost.
  double best_cost = std::numeric_limits<double>::infinity();
  BoxQp3Result best{};
  bool found = false;
  for (int code = 1; code < 27; ++code) {
    std::array<Face, 3> face{};
    int rest = code;
    for (auto& f : face) {
      f = static_cast<Face>(rest % 3);
      rest /= 3;
    }
    if (!on_face(face, u, mask)) {
      continue;
    }
    if (kkt(face, u)) {
      return done(u, mask);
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
