#include "firmware/allocation/power_qp.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <Eigen/Cholesky>

namespace dp::allocation {
namespace {

enum class Bound : std::int8_t { kLower = -1, kFree = 0, kUpper = 1 };

}  // namespace

PowerQpResult solve_power_qp(const PowerQpProblem& p, int max_iterations) noexcept {
  PowerQpResult r;
  std::array<Bound, kMaxVariables> state{};
  for (std::size_t i = 0; i < p.n; ++i) {
    const double f = std::clamp(p.f0[i], p.lo[i], p.hi[i]);
    r.f[i] = f;
    if (f <= p.lo[i]) {
      state[i] = Bound::kLower;
    } else if (f >= p.hi[i]) {
      state[i] = Bound::kUpper;
    } else {
      state[i] = Bound::kFree;
    }
  }
  std::array<double, kMaxVariables> target{};
  for (int it = 0; it < max_iterations; ++it) {
    r.iterations = it + 1;
    // Minimiser over the free set with the working set held.
    Matrix3 m = p.eps.asDiagonal();
    Vector3 rhs = p.t;
    for (std::size_t i = 0; i < p.n; ++i) {
      const auto col = p.b.col(static_cast<Eigen::Index>(i));
      if (state[i] == Bound::kFree) {
        m.noalias() += (col * col.transpose()) / p.w[i];
      } else {
        rhs -= col * r.f[i];
      }
    }
    r.nu = m.llt().solve(rhs);
    double alpha = 1.0;
    std::size_t blocking = p.n;
    Bound blocking_side = Bound::kFree;
    for (std::size_t i = 0; i < p.n; ++i) {
      if (state[i] != Bound::kFree) {
        continue;
      }
      target[i] = p.b.col(static_cast<Eigen::Index>(i)).dot(r.nu) / p.w[i];
      const double d = target[i] - r.f[i];
      if (target[i] < p.lo[i] && d < 0.0) {
        const double a = (p.lo[i] - r.f[i]) / d;
        if (a < alpha) {
          alpha = a;
          blocking = i;
          blocking_side = Bound::kLower;
        }
      } else if (target[i] > p.hi[i] && d > 0.0) {
        const double a = (p.hi[i] - r.f[i]) / d;
        if (a < alpha) {
          alpha = a;
          blocking = i;
          blocking_side = Bound::kUpper;
        }
      }
    }
    alpha = std::max(alpha, 0.0);
    for (std::size_t i = 0; i < p.n; ++i) {
      if (state[i] == Bound::kFree) {
        r.f[i] = std::clamp(r.f[i] + alpha * (target[i] - r.f[i]), p.lo[i], p.hi[i]);
      }
    }
    if (blocking < p.n) {
      r.f[blocking] = (blocking_side == Bound::kLower) ? p.lo[blocking] : p.hi[blocking];
      state[blocking] = blocking_side;
      continue;
    }
    // At the minimiser of this working set: release the bound with the most wrong-signed
    // multiplier, or stop (KKT satisfied).
    std::size_t release = p.n;
    double worst = 0.0;
    for (std::size_t i = 0; i < p.n; ++i) {
      if (state[i] == Bound::kFree || p.lo[i] >= p.hi[i]) {
        continue;
      }
      const double c = p.b.col(static_cast<Eigen::Index>(i)).dot(r.nu);
      const double g = p.w[i] * r.f[i] - c;
      const double tol = 1.0e-12 * (std::fabs(c) + p.w[i] * std::fabs(r.f[i])) + 1.0e-15;
      const double violation = (state[i] == Bound::kLower) ? -g : g;
      if (violation > tol && violation > worst) {
        worst = violation;
        release = i;
      }
    }
    if (release == p.n) {
      r.converged = true;
      return r;
    }
    state[release] = Bound::kFree;
  }
  return r;
}

}  // namespace dp::allocation
