// Irregular sea as N harmonic components (Fossen 2021, eqs. 10.83 and 10.96): component i has
// frequency w_i drawn uniformly inside its bin (so the sum never repeats within a simulation;
// equal spacing would repeat every 2 pi / dw), amplitude sqrt(2 S(w_i) dw), a seeded random
// phase and, with spreading, a direction drawn from the cos^2s spreading function.
// First-order loads: complex force RAOs interpolated in frequency (once, at build) and in
// relative heading (every step). Second-order: mean drift sum a_i^2 D(w_i, beta_i), optionally
// slowly varying by Newman's approximation.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "sim_host/plant/core/types.hpp"
#include "sim_host/plant/environment/wave_spectrum.hpp"
#include "sim_host/plant/vessel/vessel_model.hpp"

namespace dp::plant {

enum class WaveDriftMode { kNone, kMean, kNewman };

struct SeaState {
  WaveSpectrumParameters spectrum;
  double from_direction_rad = 0.0;    // NED, clockwise from north, where the waves come FROM
  double spreading_exponent_s = 0.0;  // 0: long-crested; else cos^(2s) spreading
  int components = 100;
  double min_frequency_factor = 0.4;  // band [f_min w_p, f_max w_p]
  double max_frequency_factor = 3.5;
  WaveDriftMode drift = WaveDriftMode::kMean;
};

struct WaveComponent {
  double omega_rad_s;
  double amplitude_m;
  double wave_number_rad_m;
  double phase_rad;
  double propagation_rad;  // NED direction the component travels to
};

// Wave loads at the start, middle and end of one integration step (for RK4's stages).
struct WaveStepLoads {
  std::array<Vector6, 3> first_order_N{{Vector6::Zero(), Vector6::Zero(), Vector6::Zero()}};
  std::array<Vector6, 3> drift_N{{Vector6::Zero(), Vector6::Zero(), Vector6::Zero()}};
  double elevation_m = 0.0;  // at the CO at the start of the step
};

class WaveField {
 public:
  WaveField() = default;
  // `vessel` may be null: elevation only (no loads).
  WaveField(const SeaState& sea, const VesselModel* vessel, std::uint64_t seed);

  const std::vector<WaveComponent>& components() const { return components_; }
  bool active() const { return !components_.empty(); }

  // Elevation at a NED point (deep water, k = w^2 / g).
  double elevation_m(double time_s, double north_m, double east_m) const;

  // Loads for a step from t to t + h with the pose (north, east, heading) held over the step.
  void step_loads(double time_s, double step_s, double north_m, double east_m, double heading_rad,
                  WaveStepLoads& out) const;

 private:
  SeaState sea_;
  std::vector<WaveComponent> components_;
  // RAO interpolated to each component's frequency: [component][heading][dof] re and im.
  std::vector<double> rao_re_;
  std::vector<double> rao_im_;
  std::vector<double> drift_;  // [component][heading][dof]
  std::vector<double> headings_rad_;
  bool has_loads_ = false;
};

}  // namespace dp::plant
