#include "sim_host/plant/environment/wave_spectrum.hpp"

#include <cmath>

#include "sim_host/plant/core/types.hpp"

namespace dp::plant {

double wave_spectrum_density(const WaveSpectrumParameters& p, double omega_rad_s) {
  const double w = omega_rad_s;
  if (p.type == WaveSpectrumType::kNone || w <= 0.0 || p.significant_height_m <= 0.0) {
    return 0.0;
  }
  const double w0 = 2.0 * kPi / p.peak_period_s;
  const double hs2 = p.significant_height_m * p.significant_height_m;
  const double pm =
      5.0 / 16.0 * hs2 * std::pow(w0, 4) * std::pow(w, -5) * std::exp(-1.25 * std::pow(w0 / w, 4));
  if (p.type == WaveSpectrumType::kPiersonMoskowitz) {
    return pm;
  }
  const double sigma = w <= w0 ? 0.07 : 0.09;
  const double r = std::exp(-(w - w0) * (w - w0) / (2.0 * sigma * sigma * w0 * w0));
  return pm * (1.0 - 0.287 * std::log(p.gamma)) * std::pow(p.gamma, r);
}

}  // namespace dp::plant
