#include "sim_host/plant/sensors/flat_earth.hpp"

#include <cmath>

#include "sim_host/plant/core/types.hpp"

namespace dp::plant {

LatLon flat_earth_to_geodetic(const GeodeticDatum& datum, double north_m, double east_m) {
  constexpr double a = 6378137.0;            // WGS-84 semi-major axis
  constexpr double f = 1.0 / 298.257223563;  // WGS-84 flattening
  constexpr double e2 = 2.0 * f - f * f;
  const double mu0 = datum.latitude_deg * kRadPerDeg;
  const double s = std::sin(mu0);
  const double den = 1.0 - e2 * s * s;
  const double r_n = a / std::sqrt(den);      // prime vertical radius
  const double r_m = r_n * (1.0 - e2) / den;  // meridian radius
  const double dmu = north_m / r_m;
  const double dl = east_m / (r_n * std::cos(mu0));
  // Longitude in [-180, 180): east of a datum next to the 180 deg meridian is -179.9... deg (the
  // PGN 129025 field's range), not 180.0...
  double lon = std::fmod(datum.longitude_deg + dl * kDegPerRad + 180.0, 360.0);
  if (lon < 0.0) {
    lon += 360.0;
  }
  return {datum.latitude_deg + dmu * kDegPerRad, lon - 180.0};
}

}  // namespace dp::plant
