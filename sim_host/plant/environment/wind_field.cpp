#include "sim_host/plant/environment/wind_field.hpp"

#include <cmath>
#include <random>

namespace dp::plant {

double norsok_gust_spectrum(double mean_speed_m_s, double frequency_hz) {
  const double u10 = mean_speed_m_s;  // the formula's symbols
  const double f = frequency_hz;
  if (u10 <= 0.0 || f <= 0.0) {
    return 0.0;
  }
  constexpr double n = 0.468;
  const double x = 172.0 * f * std::pow(u10 / 10.0, -0.75);
  return 320.0 * (u10 / 10.0) * (u10 / 10.0) / std::pow(1.0 + std::pow(x, n), 5.0 / (3.0 * n));
}

double harris_gust_spectrum(double mean_speed_m_s, double frequency_hz) {
  const double u10 = mean_speed_m_s;  // the formula's symbols
  const double f = frequency_hz;
  if (u10 <= 0.0 || f <= 0.0) {
    return 0.0;
  }
  constexpr double kappa = 0.0026, length = 1800.0;
  const double x = length * f / u10;
  return 4.0 * kappa * length * u10 / std::pow(2.0 + x * x, 5.0 / 6.0);
}

WindField::WindField(const WindConditions& c, std::uint64_t seed) : conditions_(c) {
  if (c.gust == GustSpectrum::kNone || c.mean_speed_m_s <= 0.0 || c.gust_components <= 0) {
    return;
  }
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // Band 0.0005-0.5 Hz: the slow gusts that matter for DP (periods 2 s to 30 min).
  const double f_lo = 0.0005, f_hi = 0.5;
  const auto n = static_cast<double>(c.gust_components);
  const double df = (f_hi - f_lo) / n;
  for (int i = 0; i < c.gust_components; ++i) {
    const double f = f_lo + (static_cast<double>(i) + unit(rng)) * df;
    const double s = c.gust == GustSpectrum::kNorsok ? norsok_gust_spectrum(c.mean_speed_m_s, f)
                                                     : harris_gust_spectrum(c.mean_speed_m_s, f);
    gust_.push_back({2.0 * kPi * f, std::sqrt(2.0 * s * df), 2.0 * kPi * unit(rng)});
  }
}

double WindField::speed_m_s(double t) const {
  double u = conditions_.mean_speed_m_s;
  for (const auto& g : gust_) {
    u += g.amplitude_m_s * std::cos(g.omega_rad_s * t + g.phase_rad);
  }
  return u > 0.0 ? u : 0.0;
}

Vector3 WindField::velocity_ned(double time_s, double height_above_sea_m) const {
  const double t = time_s;
  const double z = height_above_sea_m;
  const double u10 = speed_m_s(t);
  const double u = z > 0.0 ? u10 * std::pow(z / 10.0, conditions_.profile_exponent) : u10;
  const double to = conditions_.from_direction_rad + kPi;
  return Vector3(u * std::cos(to), u * std::sin(to), 0.0);
}

Vector6 blendermann_wind_loads(const WindLoadModel& model, const Vector3& air_velocity_body_m_s) {
  const WindLoadModel& m = model;
  const Vector3& air_body = air_velocity_body_m_s;
  Vector6 tau = Vector6::Zero();
  const double vr2 = air_body[0] * air_body[0] + air_body[1] * air_body[1];
  if (vr2 <= 0.0) {
    return tau;
  }
  // gamma: direction the relative wind comes from, relative to the bow, positive to starboard.
  const double gamma = std::atan2(-air_body[1], -air_body[0]);
  const double g = std::abs(gamma);
  const double sign = gamma >= 0.0 ? 1.0 : -1.0;
  const double cdl_af = g <= 0.5 * kPi ? m.cd_longitudinal_bow : m.cd_longitudinal_stern;
  const double cdl = cdl_af * m.frontal_area_m2 / m.lateral_area_m2;
  const double s2g = std::sin(2.0 * g);
  const double den = 1.0 - 0.5 * m.delta * (1.0 - cdl / m.cd_transverse) * s2g * s2g;
  const double cx = -cdl_af * std::cos(g) / den;
  // Fossen's angle of attack is -gamma, so CY = CD_t sin(-gamma): wind from starboard pushes to
  // port (Y < 0).
  const double cy = -sign * m.cd_transverse * std::sin(g) / den;
  const double hm = m.lateral_area_m2 / m.length_overall_m;
  const double ck = m.kappa * (m.lateral_centroid_height_m / hm) * cy;
  const double cn = (m.lateral_centroid_x_m / m.length_overall_m - 0.18 * (g - 0.5 * kPi)) * cy;
  const double q = 0.5 * m.air_density_kg_m3 * vr2;
  tau[kSurge] = q * cx * m.frontal_area_m2;
  tau[kSway] = q * cy * m.lateral_area_m2;
  // Roll: the lateral force acts above the CO (z = -h in body axes), so K = -z Y = +h Y:
  // the vessel heels to leeward (Fossen 2021, Sec. 10.1.2: K = q CK A_L H_m).
  tau[kRoll] = q * ck * m.lateral_area_m2 * hm;
  tau[kYaw] = q * cn * m.lateral_area_m2 * m.length_overall_m;
  return tau;
}

}  // namespace dp::plant
