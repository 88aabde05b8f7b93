// Latitude/longitude -> local NED (flat-earth tangent plane) and antenna lever-arm correction.
//
// Flat-earth approximation about the origin (lat0, lon0) with the WGS-84 radii of curvature
// (Fossen 2021, Sec. 2.5.1; Farrell 2008, Sec. 2.3):
//   R_N = a / sqrt(1 - e^2 sin^2 lat0)            (prime vertical)
//   R_M = R_N (1 - e^2) / (1 - e^2 sin^2 lat0)     (meridian)
//   north = (lat - lat0) R_M,   east = wrap(lon - lon0) R_N cos(lat0)
// Error below 1 cm within 5 km of the origin for DP ranges (second-order terms ~ d^2 / R).
//
// Lever arm: the antenna at r_b (body, from the CO) is at p_CO + R_zyx(phi, theta, psi) r_b
// (Fossen 2021 eq. 2.18), so p_CO = p_ant - [R_zyx r_b]_(north, east).
#pragma once

#include "firmware/estimation/types.hpp"
#include "hal/base/status.hpp"

namespace dp::estimation {

class LocalFrame {
 public:
  /// Sets the origin. kInvalidArgument unless |lat0| < 89 deg and lon0 in [-pi, pi], finite. O(1).
  [[nodiscard]] Status init(double lat0_rad, double lon0_rad) noexcept;
  /// North/east of (lat, lon) relative to the origin, m. Caller checks finiteness. O(1).
  [[nodiscard]] Vector2 to_ned(double lat_rad, double lon_rad) const noexcept;
  /// The inverse of to_ned: latitude and longitude (longitude wrapped to (-pi, pi]) of a point
  /// given in north/east metres from the origin. O(1).
  void to_geodetic(const Vector2& ne_m, double& lat_rad, double& lon_rad) const noexcept;
  [[nodiscard]] bool valid() const noexcept { return valid_; }
  [[nodiscard]] double lat0_rad() const noexcept { return lat0_rad_; }
  [[nodiscard]] double lon0_rad() const noexcept { return lon0_rad_; }

 private:
  double lat0_rad_{0.0};
  double lon0_rad_{0.0};
  double r_meridian_m_{0.0};
  double r_east_m_{0.0};  ///< R_N cos(lat0)
  bool valid_{false};
};

/// The datum grid: a datum is kept on whole multiples of this (1e-5 deg, at most 0.56 m from
/// the point given), so that DpDatum (firmware/protocol/dp_can.dbc, factor 1e-5 deg) carries it
/// exactly and a panel converts latitude/longitude with the very origin dpfw uses.
inline constexpr double kDatumGridDeg = 1e-5;
/// `angle_rad` rounded to the datum grid. O(1).
[[nodiscard]] double to_datum_grid(double angle_rad) noexcept;

/// Horizontal position of the CO from the antenna position, body lever arm r_b = [x y z] (m)
/// and attitude (roll phi, pitch theta, heading psi; rad). O(1).
[[nodiscard]] Vector2 lever_arm_correct(const Vector2& antenna_ne, const Vector3& lever_body_m,
                                        double roll_rad, double pitch_rad,
                                        double heading_rad) noexcept;

}  // namespace dp::estimation
