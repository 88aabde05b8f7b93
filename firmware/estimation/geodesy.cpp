#include "firmware/estimation/geodesy.hpp"

#include <cmath>

namespace dp::estimation {
namespace {
// WGS-84 (NIMA TR8350.2): semi-major axis and first eccentricity squared.
constexpr double kWgs84A = 6378137.0;
constexpr double kWgs84E2 = 6.69437999014e-3;
}  // namespace

Status LocalFrame::init(double lat0_rad, double lon0_rad) noexcept {
  constexpr double kMaxLat = 89.0 * dp::kRadPerDeg;
  if (!std::isfinite(lat0_rad) || !std::isfinite(lon0_rad) || std::fabs(lat0_rad) > kMaxLat ||
      std::fabs(lon0_rad) > kPi) {
    return Status::kInvalidArgument;
  }
  const double s = std::sin(lat0_rad);
  const double den = 1.0 - kWgs84E2 * s * s;
  const double r_n = kWgs84A / std::sqrt(den);
  lat0_rad_ = lat0_rad;
  lon0_rad_ = lon0_rad;
  r_meridian_m_ = r_n * (1.0 - kWgs84E2) / den;
  r_east_m_ = r_n * std::cos(lat0_rad);
  valid_ = true;
  return Status::kOk;
}

Vector2 LocalFrame::to_ned(double lat_rad, double lon_rad) const noexcept {
  return Vector2{(lat_rad - lat0_rad_) * r_meridian_m_,
                 wrap_to_pi(lon_rad - lon0_rad_) * r_east_m_};
}

void LocalFrame::to_geodetic(const Vector2& ne_m, double& lat_rad, double& lon_rad) const noexcept {
  lat_rad = lat0_rad_ + ne_m.x() / r_meridian_m_;
  lon_rad = wrap_to_pi(lon0_rad_ + ne_m.y() / r_east_m_);
}

double to_datum_grid(double angle_rad) noexcept {
  const double deg = angle_rad / dp::kRadPerDeg;
  const double on_grid_deg = std::round(deg / kDatumGridDeg) * kDatumGridDeg;
  // A value already on the grid is kept as given (not moved by a rounding of its last bits).
  return std::fabs(on_grid_deg - deg) < 1e-9 ? angle_rad : on_grid_deg * dp::kRadPerDeg;
}

Vector2 lever_arm_correct(const Vector2& antenna_ne, const Vector3& lever_body_m, double roll_rad,
                          double pitch_rad, double heading_rad) noexcept {
  // First two rows of R_zyx = Rz(psi) Ry(theta) Rx(phi) (Fossen 2021 eq. 2.18).
  const double cphi = std::cos(roll_rad);
  const double sphi = std::sin(roll_rad);
  const double cth = std::cos(pitch_rad);
  const double sth = std::sin(pitch_rad);
  const double cpsi = std::cos(heading_rad);
  const double spsi = std::sin(heading_rad);
  const double x = lever_body_m.x();
  const double y = lever_body_m.y();
  const double z = lever_body_m.z();
  const double north = cpsi * cth * x + (-spsi * cphi + cpsi * sth * sphi) * y +
                       (spsi * sphi + cpsi * cphi * sth) * z;
  const double east = spsi * cth * x + (cpsi * cphi + sphi * sth * spsi) * y +
                      (-cpsi * sphi + sth * spsi * cphi) * z;
  return antenna_ne - Vector2{north, east};
}

}  // namespace dp::estimation
