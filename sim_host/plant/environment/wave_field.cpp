#include "sim_host/plant/environment/wave_field.hpp"

#include "sim_host/plant/environment/table_interpolation.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace dp::plant {
namespace {

double sample_spreading(double s, std::mt19937_64& rng) {
  // Rejection sampling of D(mu) ~ cos^(2s)(mu), |mu| < pi/2.
  std::uniform_real_distribution<double> u(-0.5 * kPi, 0.5 * kPi);
  std::uniform_real_distribution<double> v(0.0, 1.0);
  for (;;) {
    const double mu = u(rng);
    if (v(rng) <= std::pow(std::cos(mu), 2.0 * s)) {
      return mu;
    }
  }
}

}  // namespace

WaveField::WaveField(const SeaState& sea, const VesselModel* vessel, std::uint64_t seed)
    : sea_(sea) {
  if (sea.spectrum.type == WaveSpectrumType::kNone || sea.spectrum.significant_height_m <= 0.0 ||
      sea.components <= 0) {
    return;
  }
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double g = vessel != nullptr ? vessel->gravity_m_s2 : 9.81;
  const double wp = 2.0 * kPi / sea.spectrum.peak_period_s;
  const double w_lo = sea.min_frequency_factor * wp;
  const double w_hi = sea.max_frequency_factor * wp;
  const auto n = static_cast<std::size_t>(sea.components);
  const double dw = (w_hi - w_lo) / static_cast<double>(n);
  const double mean_propagation = sea.from_direction_rad + kPi;
  components_.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double w = w_lo + (static_cast<double>(i) + unit(rng)) * dw;
    WaveComponent c{};
    c.omega_rad_s = w;
    c.amplitude_m = std::sqrt(2.0 * wave_spectrum_density(sea.spectrum, w) * dw);
    c.wave_number_rad_m = w * w / g;
    c.phase_rad = 2.0 * kPi * unit(rng);
    c.propagation_rad =
        mean_propagation +
        (sea.spreading_exponent_s > 0.0 ? sample_spreading(sea.spreading_exponent_s, rng) : 0.0);
    components_.push_back(c);
  }
  if (vessel == nullptr) {
    return;
  }
  has_loads_ = true;

  const auto& rao = vessel->wave_force;
  const auto& drift = vessel->wave_drift;
  headings_rad_ = rao.headings_rad;
  const std::size_t nh = headings_rad_.size();
  rao_re_.assign(n * nh * 6, 0.0);
  rao_im_.assign(n * nh * 6, 0.0);
  drift_.assign(n * nh * 6, 0.0);
  const bool same_headings = drift.headings_rad.size() == nh;
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t f0 = 0;
    double fw = 0.0;
    bracket(rao.frequencies_rad_s, components_[i].omega_rad_s, f0, fw);
    std::size_t d0 = 0;
    double dwt = 0.0;
    bracket(drift.frequencies_rad_s, components_[i].omega_rad_s, d0, dwt);
    for (std::size_t h = 0; h < nh; ++h) {
      for (int dof = 0; dof < 6; ++dof) {
        const std::size_t k = (i * nh + h) * 6 + static_cast<std::size_t>(dof);
        rao_re_[k] =
            (1.0 - fw) * rao.re[rao.index(dof, f0, h)] + fw * rao.re[rao.index(dof, f0 + 1, h)];
        rao_im_[k] =
            (1.0 - fw) * rao.im[rao.index(dof, f0, h)] + fw * rao.im[rao.index(dof, f0 + 1, h)];
        if (same_headings) {
          drift_[k] = (1.0 - dwt) * drift.coefficients[drift.index(dof, d0, h)] +
                      dwt * drift.coefficients[drift.index(dof, d0 + 1, h)];
        }
      }
    }
  }
}

double WaveField::elevation_m(double t, double north_m, double east_m) const {
  double z = 0.0;
  for (const auto& c : components_) {
    const double kx = c.wave_number_rad_m * (north_m * std::cos(c.propagation_rad) +
                                             east_m * std::sin(c.propagation_rad));
    z += c.amplitude_m * std::cos(c.omega_rad_s * t - kx + c.phase_rad);
  }
  return z;
}

void WaveField::step_loads(double time_s, double step_s, double north_m, double east_m,
                           double heading_rad, WaveStepLoads& out) const {
  const double t = time_s;
  const double h = step_s;
  for (std::size_t s = 0; s < 3; ++s) {
    out.first_order_N[s].setZero();
    out.drift_N[s].setZero();
  }
  out.elevation_m = 0.0;
  if (components_.empty()) {
    return;
  }
  const std::size_t nh = headings_rad_.size();
  Vector6 newman = Vector6::Zero();
  Vector6 newman_half = Vector6::Zero();
  Vector6 newman_end = Vector6::Zero();
  Vector6 mean_drift = Vector6::Zero();
  for (std::size_t i = 0; i < components_.size(); ++i) {
    const auto& c = components_[i];
    const double cp = std::cos(c.propagation_rad), sp = std::sin(c.propagation_rad);
    const double theta =
        c.omega_rad_s * t - c.wave_number_rad_m * (north_m * cp + east_m * sp) + c.phase_rad;
    // Angle addition gives the mid and end stage phases from one sincos per component.
    const double c0 = std::cos(theta), s0 = std::sin(theta);
    const double ch = std::cos(0.5 * c.omega_rad_s * h), sh = std::sin(0.5 * c.omega_rad_s * h);
    const double c1 = c0 * ch - s0 * sh, s1 = s0 * ch + c0 * sh;
    const double c2 = c1 * ch - s1 * sh, s2 = s1 * ch + c1 * sh;
    out.elevation_m += c.amplitude_m * c0;
    if (!has_loads_) {
      continue;
    }
    // Relative heading of propagation w.r.t. the bow: 0 following sea, pi head sea (MSS).
    std::size_t h0 = 0, h1 = 0;
    double hw = 0.0;
    heading_bracket(headings_rad_, c.propagation_rad - heading_rad, h0, h1, hw);
    const double* re0 = &rao_re_[(i * nh + h0) * 6];
    const double* re1 = &rao_re_[(i * nh + h1) * 6];
    const double* im0 = &rao_im_[(i * nh + h0) * 6];
    const double* im1 = &rao_im_[(i * nh + h1) * 6];
    const double* dr0 = &drift_[(i * nh + h0) * 6];
    const double* dr1 = &drift_[(i * nh + h1) * 6];
    const double a = c.amplitude_m;
    for (int d = 0; d < 6; ++d) {
      const double re = (1.0 - hw) * re0[d] + hw * re1[d];
      const double im = (1.0 - hw) * im0[d] + hw * im1[d];
      // Re(H a e^{j theta}) = a (Re H cos theta - Im H sin theta)
      out.first_order_N[0][d] += a * (re * c0 - im * s0);
      out.first_order_N[1][d] += a * (re * c1 - im * s1);
      out.first_order_N[2][d] += a * (re * c2 - im * s2);
      const double dc = (1.0 - hw) * dr0[d] + hw * dr1[d];
      mean_drift[d] += a * a * dc;
      if (sea_.drift == WaveDriftMode::kNewman) {
        const double q = a * std::sqrt(std::abs(dc));
        newman[d] += q * c0;
        newman_half[d] += q * c1;
        newman_end[d] += q * c2;
      }
    }
  }
  if (!has_loads_ || sea_.drift == WaveDriftMode::kNone) {
    return;
  }
  if (sea_.drift == WaveDriftMode::kMean) {
    for (std::size_t s = 0; s < 3; ++s) {
      out.drift_N[s] = mean_drift;
    }
    return;
  }
  // Newman (1974): F(t) = 2 sign(mean) (sum a_i sqrt|D_i| cos theta_i)^2, whose mean is the
  // mean drift when the coefficients vary slowly with frequency.
  for (int d = 0; d < 6; ++d) {
    const double sgn = mean_drift[d] >= 0.0 ? 1.0 : -1.0;
    out.drift_N[0][d] = 2.0 * sgn * newman[d] * newman[d];
    out.drift_N[1][d] = 2.0 * sgn * newman_half[d] * newman_half[d];
    out.drift_N[2][d] = 2.0 * sgn * newman_end[d] * newman_end[d];
  }
}

}  // namespace dp::plant
