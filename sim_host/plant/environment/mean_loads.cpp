#include "sim_host/plant/environment/mean_loads.hpp"

#include <cmath>

#include "sim_host/plant/dynamics/vessel_dynamics.hpp"
#include "sim_host/plant/environment/table_interpolation.hpp"
#include "sim_host/plant/environment/wave_spectrum.hpp"
#include "sim_host/plant/vessel/fluid_memory.hpp"

namespace dp::plant {

Vector6 mean_wind_load(const VesselModel& vessel, double speed_m_s, double from_rad,
                       double heading_rad) {
  if (speed_m_s <= 0.0) {
    return Vector6::Zero();
  }
  // Air velocity (where it blows TO) in NED, then in body axes; the hull is at rest.
  const Vector3 air_ned(-speed_m_s * std::cos(from_rad), -speed_m_s * std::sin(from_rad), 0.0);
  const Vector3 air_body = rotation_ned_from_body(heading_rad).transpose() * air_ned;
  return blendermann_wind_loads(vessel.wind, air_body);
}

Vector6 mean_drift_load(const VesselModel& vessel, const SeaState& sea, double heading_rad) {
  Vector6 out = Vector6::Zero();
  const WaveDriftTable& t = vessel.wave_drift;
  if (sea.spectrum.type == WaveSpectrumType::kNone || sea.spectrum.significant_height_m <= 0.0 ||
      sea.spectrum.peak_period_s <= 0.0 || t.frequencies_rad_s.size() < 2U ||
      t.headings_rad.empty() || t.headings_rad.size() != vessel.wave_force.headings_rad.size()) {
    return out;
  }
  // Relative heading of propagation w.r.t. the bow: 0 following sea, pi head sea (as the plant).
  std::size_t h0 = 0, h1 = 0;
  double hw = 0.0;
  heading_bracket(vessel.wave_force.headings_rad, sea.from_direction_rad + kPi - heading_rad, h0,
                  h1, hw);
  const double wp = 2.0 * kPi / sea.spectrum.peak_period_s;
  const double w_lo = sea.min_frequency_factor * wp;
  const double w_hi = sea.max_frequency_factor * wp;
  const double dw = (w_hi - w_lo) / kMeanDriftSteps;
  for (int k = 0; k <= kMeanDriftSteps; ++k) {
    const double w = w_lo + k * dw;
    const double weight = (k == 0 || k == kMeanDriftSteps) ? 0.5 : 1.0;
    const double s2 = 2.0 * wave_spectrum_density(sea.spectrum, w) * dw * weight;
    std::size_t f0 = 0;
    double fw = 0.0;
    bracket(t.frequencies_rad_s, w, f0, fw);
    for (int d = 0; d < 6; ++d) {
      const double c0 = (1.0 - fw) * t.coefficients[t.index(d, f0, h0)] +
                        fw * t.coefficients[t.index(d, f0 + 1, h0)];
      const double c1 = (1.0 - fw) * t.coefficients[t.index(d, f0, h1)] +
                        fw * t.coefficients[t.index(d, f0 + 1, h1)];
      out[d] += s2 * ((1.0 - hw) * c0 + hw * c1);
    }
  }
  return out;
}

Vector6 mean_current_load(const VesselModel& vessel, double speed_m_s, double to_rad,
                          double heading_rad) {
  if (speed_m_s <= 0.0) {
    return Vector6::Zero();
  }
  const Vector3 current_ned(speed_m_s * std::cos(to_rad), speed_m_s * std::sin(to_rad), 0.0);
  Vector6 nu_r = Vector6::Zero();
  nu_r.head<3>() = -(rotation_ned_from_body(heading_rad).transpose() * current_ned);
  const VesselDynamics dynamics(vessel);
  Vector6 load = -dynamics.damping_force(nu_r);
  // The memory's steady state under a constant nu_r: mu_i = K_ij(0) nu_r_j.
  for (const FluidMemoryPair& pair : vessel.fluid_memory) {
    load[pair.output_dof] -= memory_frequency_response(pair, 0.0).real() * nu_r[pair.input_dof];
  }
  return load;
}

MeanLoads mean_environment_loads(const VesselModel& vessel, const WindConditions& wind,
                                 const SeaState& sea, const CurrentConditions& current,
                                 double heading_rad) {
  MeanLoads m;
  m.wind_N = mean_wind_load(vessel, wind.mean_speed_m_s, wind.from_direction_rad, heading_rad);
  m.drift_N = sea.drift == WaveDriftMode::kNone ? Vector6::Zero().eval()
                                                : mean_drift_load(vessel, sea, heading_rad);
  m.current_N = mean_current_load(vessel, current.speed_m_s, current.to_direction_rad, heading_rad);
  return m;
}

}  // namespace dp::plant
