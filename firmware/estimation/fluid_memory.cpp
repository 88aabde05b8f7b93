#include "firmware/estimation/fluid_memory.hpp"

#include <cmath>

namespace dp::estimation {
namespace {

using Matrix5 = Eigen::Matrix<double, 5, 5>;

/// exp(A) by scaling and squaring with a truncated Taylor series. O(5^3 * (16 + squarings)).
Matrix5 expm(const Matrix5& a) noexcept {
  const double norm = a.cwiseAbs().rowwise().sum().maxCoeff();
  int squarings = 0;
  double scale = 1.0;
  while (norm * scale > 0.5 && squarings < 40) {
    scale *= 0.5;
    ++squarings;
  }
  const Matrix5 as = a * scale;
  Matrix5 term = Matrix5::Identity();
  Matrix5 sum = Matrix5::Identity();
  for (int k = 1; k <= 16; ++k) {
    term = term * as / static_cast<double>(k);
    sum += term;
  }
  for (int k = 0; k < squarings; ++k) {
    sum = sum * sum;
  }
  return sum;
}

}  // namespace

// Horizon of the stability check: 6.4 s, the 64 periods of the 10 Hz default.
constexpr double kStabilityHorizon_s = 6.4;

Status FluidMemory::init(const FluidMemoryConfig& cfg) noexcept {
  if (cfg.pair_count > kMemoryPairs || !std::isfinite(cfg.period_s) || cfg.period_s <= 0.0) {
    return Status::kInvalidArgument;
  }
  std::array<Eigen::Matrix<double, 4, 4>, kMemoryPairs> ad{};
  std::array<Eigen::Matrix<double, 4, 1>, kMemoryPairs> bd{};
  for (std::size_t k = 0; k < cfg.pair_count; ++k) {
    const MemoryPair& p = cfg.pairs[k];
    if (p.output_dof > 2 || p.input_dof > 2 || p.order == 0 || p.order > kMemoryOrder ||
        !p.a.allFinite() || !p.b.allFinite() || !p.c.allFinite() || !std::isfinite(p.d)) {
      return Status::kInvalidArgument;
    }
    for (std::size_t i = p.order; i < kMemoryOrder; ++i) {
      const auto ii = static_cast<Eigen::Index>(i);
      if (p.a.row(ii).any() || p.a.col(ii).any() || p.b(ii) != 0.0 || p.c(ii) != 0.0) {
        return Status::kInvalidArgument;  // padding must be zero
      }
    }
    Matrix5 aug = Matrix5::Zero();
    aug.topLeftCorner<4, 4>() = p.a * cfg.period_s;
    aug.topRightCorner<4, 1>() = p.b * cfg.period_s;
    const Matrix5 e = expm(aug);
    ad[k] = e.topLeftCorner<4, 4>();
    bd[k] = e.topRightCorner<4, 1>();
    // Stability of the identified model (strictly inside the unit circle on its own states).
    Eigen::Matrix<double, 4, 4> pw = ad[k].topLeftCorner<4, 4>();
    for (std::size_t i = p.order; i < kMemoryOrder; ++i) {
      const auto ii = static_cast<Eigen::Index>(i);
      pw(ii, ii) = 0.0;  // padded states are constant zeros (identity in Ad), exclude them
    }
    // Ad^(2^n) with 2^n periods >= kStabilityHorizon_s, many times the slowest memory time
    // constant (< 2 s): a fixed count of periods (it was 64) refused the stable model at 50 ms,
    // where 64 periods are only 3.2 s and the transient has not decayed.
    double covered_s = cfg.period_s;
    for (int s = 0; s < 20 && covered_s < kStabilityHorizon_s; ++s) {
      pw = pw * pw;
      covered_s *= 2.0;
    }
    if (!pw.allFinite() || pw.norm() >= 1.0) {
      return Status::kInvalidArgument;
    }
  }
  pairs_ = cfg.pairs;
  ad_ = ad;
  bd_ = bd;
  count_ = cfg.pair_count;
  reset();
  initialised_ = true;
  return Status::kOk;
}

void FluidMemory::reset() noexcept {
  for (auto& x : x_) {
    x.setZero();
  }
}

Vector3 FluidMemory::output(const Vector3& nu) const noexcept {
  Vector3 mu = Vector3::Zero();
  for (std::size_t k = 0; k < count_; ++k) {
    const MemoryPair& p = pairs_[k];
    const double in = nu(static_cast<Eigen::Index>(p.input_dof));
    mu(static_cast<Eigen::Index>(p.output_dof)) += (p.c * x_[k]).value() + p.d * in;
  }
  return mu;
}

Vector3 FluidMemory::step(const Vector3& nu) noexcept {
  if (!initialised_) {
    return Vector3::Zero();
  }
  for (std::size_t k = 0; k < count_; ++k) {
    const double in = nu(static_cast<Eigen::Index>(pairs_[k].input_dof));
    x_[k] = ad_[k] * x_[k] + bd_[k] * in;
  }
  return output(nu);
}

}  // namespace dp::estimation
