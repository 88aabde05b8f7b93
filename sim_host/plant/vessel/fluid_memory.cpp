#include "sim_host/plant/vessel/fluid_memory.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>

namespace dp::plant {

FluidMemory::FluidMemory(const std::vector<FluidMemoryPair>& pairs) {
  int coeff = 0;
  for (const auto& p : pairs) {
    const int n = static_cast<int>(p.a.rows());
    blocks_.push_back(Block{p.output_dof, p.input_dof, state_size_, n, coeff, p.d});
    for (int r = 0; r < n; ++r) {
      for (int c = 0; c < n; ++c) {
        a_.push_back(p.a(r, c));
      }
    }
    for (int r = 0; r < n; ++r) {
      b_.push_back(p.b(r));
      c_.push_back(p.c(r));
    }
    state_size_ += n;
    coeff += n;
  }
}

void FluidMemory::evaluate(const double* x, const Vector6& nu_r, Vector6& mu, double* x_dot) const {
  mu.setZero();
  const auto* a = a_.data();
  for (const auto& blk : blocks_) {
    const double u = nu_r[blk.input_dof];
    const double* xb = x + blk.offset;
    double* xd = x_dot + blk.offset;
    const double* bb = b_.data() + blk.coeff_offset;
    const double* cb = c_.data() + blk.coeff_offset;
    double y = blk.d * u;
    for (int r = 0; r < blk.size; ++r) {
      double acc = bb[r] * u;
      for (int c = 0; c < blk.size; ++c) {
        acc += a[r * blk.size + c] * xb[c];
      }
      xd[r] = acc;
      y += cb[r] * xb[r];
    }
    a += static_cast<std::ptrdiff_t>(blk.size) * blk.size;
    mu[blk.output_dof] += y;
  }
}

std::complex<double> memory_frequency_response(const FluidMemoryPair& pair, double omega_rad_s) {
  const Eigen::Index n = pair.a.rows();
  const Eigen::MatrixXcd s_minus_a =
      std::complex<double>(0.0, omega_rad_s) * Eigen::MatrixXcd::Identity(n, n) -
      pair.a.cast<std::complex<double>>();
  const Eigen::VectorXcd x = s_minus_a.partialPivLu().solve(pair.b.cast<std::complex<double>>());
  return pair.c.cast<std::complex<double>>().dot(x) + pair.d;  // dot conjugates the first arg;
                                                               // c is real so that is harmless
}

double memory_low_frequency_added_mass(const FluidMemoryPair& pair) {
  const auto lu = pair.a.partialPivLu();
  const Eigen::VectorXd y = lu.solve(pair.b);
  return -pair.c.dot(lu.solve(y));
}

double memory_spectral_abscissa(const FluidMemoryPair& pair) {
  const Eigen::EigenSolver<Eigen::MatrixXd> es(pair.a, false);
  double m = -1e300;
  for (Eigen::Index k = 0; k < es.eigenvalues().size(); ++k) {
    m = std::max(m, es.eigenvalues()[k].real());
  }
  return m;
}

}  // namespace dp::plant
