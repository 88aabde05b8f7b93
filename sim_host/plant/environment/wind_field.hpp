// Wind: mean speed at 10 m and direction plus an optional gust realisation from a NORSOK or
// Harris spectrum (Fossen 2021, Sec. 10.1.3), all seeded; the apparent wind at any point on the
// vessel; Blendermann (1994) loads from the relative wind at the CO.
#pragma once

#include <cstdint>
#include <vector>

#include "sim_host/plant/core/types.hpp"
#include "sim_host/plant/vessel/vessel_model.hpp"

namespace dp::plant {

enum class GustSpectrum { kNone, kNorsok, kHarris };

struct WindConditions {
  double mean_speed_m_s = 0.0;      // at 10 m above the sea
  double from_direction_rad = 0.0;  // NED, clockwise from north, where the wind comes FROM
  GustSpectrum gust = GustSpectrum::kNone;
  int gust_components = 60;
  double profile_exponent = 0.11;  // power-law profile U(z) = U10 (z/10)^a (DNV-RP-C205 2.3.2)
};

// Gust spectra S(f) in (m/s)^2/Hz at 10 m.
// NORSOK N-003: S = 320 (U10/10)^2 / (1 + x^n)^(5/(3n)), x = 172 f (U10/10)^-0.75, n = 0.468.
double norsok_gust_spectrum(double mean_speed_m_s, double frequency_hz);
// Harris (1971): S = 4 kappa L U10 / (2 + (L f / U10)^2)^(5/6), kappa = 0.0026, L = 1800 m.
double harris_gust_spectrum(double mean_speed_m_s, double frequency_hz);

class WindField {
 public:
  WindField() = default;
  WindField(const WindConditions& conditions, std::uint64_t seed);

  // Along-wind speed at 10 m (mean + gust).
  double speed_m_s(double time_s) const;
  // Wind velocity (where the air moves TO) in NED at height z_up above the sea.
  Vector3 velocity_ned(double time_s, double height_above_sea_m) const;
  const WindConditions& conditions() const { return conditions_; }

 private:
  WindConditions conditions_;
  struct Component {
    double omega_rad_s;
    double amplitude_m_s;
    double phase_rad;
  };
  std::vector<Component> gust_;
};

// Blendermann wind loads (X, Y, 0, K, 0, N) about the CO from the water-line relative wind:
// relative_velocity_body = wind velocity minus vessel velocity in body axes (air relative to hull).
// Angle of attack gamma = atan2(-v, -u) of the air seen from the hull (0 = wind from ahead).
Vector6 blendermann_wind_loads(const WindLoadModel& model, const Vector3& air_velocity_body_m_s);

}  // namespace dp::plant
