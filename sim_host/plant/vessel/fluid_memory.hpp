// Fluid-memory term mu of the unified model (paper eqs. 6 and 14; Fossen 2021, Ch. 5-6): the
// convolution integral of the retardation functions replaced by one state-space realisation per
// coupled DOF pair, driven by the water-relative velocity nu_r.
#pragma once

#include <complex>
#include <vector>

#include "sim_host/plant/core/types.hpp"
#include "sim_host/plant/vessel/vessel_model.hpp"

namespace dp::plant {

class FluidMemory {
 public:
  FluidMemory() = default;
  explicit FluidMemory(const std::vector<FluidMemoryPair>& pairs);

  int state_size() const { return state_size_; }
  int pair_count() const { return static_cast<int>(blocks_.size()); }

  // mu = C x + D nu_r and x_dot = A x + B nu_r for all pairs; x and x_dot have state_size().
  void evaluate(const double* x, const Vector6& nu_r, Vector6& mu, double* x_dot) const;

 private:
  struct Block {
    int output_dof;
    int input_dof;
    int offset;
    int size;
    int coeff_offset;  // into a_ (size*size), b_ and c_ (size)
    double d;
  };
  std::vector<Block> blocks_;
  std::vector<double> a_;
  std::vector<double> b_;
  std::vector<double> c_;
  int state_size_ = 0;
};

// K(jw) = C (jw I - A)^-1 B + D of one pair: Re K = B(w), Im K / w = A(w) - A(inf).
std::complex<double> memory_frequency_response(const FluidMemoryPair& pair, double omega_rad_s);

// The pair's zero-frequency added mass dK/ds at s = 0 = -C A^-2 B (what the memory adds to the
// low-frequency inertia).
double memory_low_frequency_added_mass(const FluidMemoryPair& pair);

// Largest real part of the eigenvalues of A (stable if negative).
double memory_spectral_abscissa(const FluidMemoryPair& pair);

}  // namespace dp::plant
