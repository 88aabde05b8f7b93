#include "firmware/estimation/wind_model.hpp"

#include <cmath>

namespace dp::estimation {

Status WindModel::init(const WindModelConfig& cfg) noexcept {
  const bool finite = std::isfinite(cfg.frontal_area_m2) && std::isfinite(cfg.lateral_area_m2) &&
                      std::isfinite(cfg.lateral_centroid_x_m) &&
                      std::isfinite(cfg.length_overall_m) && std::isfinite(cfg.air_density_kg_m3) &&
                      std::isfinite(cfg.cd_t) && std::isfinite(cfg.cd_l_af_bow) &&
                      std::isfinite(cfg.cd_l_af_stern) && std::isfinite(cfg.delta);
  if (!finite || cfg.frontal_area_m2 <= 0.0 || cfg.lateral_area_m2 <= 0.0 ||
      cfg.length_overall_m <= 0.0 || cfg.air_density_kg_m3 <= 0.0 || cfg.cd_t <= 0.0 ||
      cfg.cd_l_af_bow <= 0.0 || cfg.cd_l_af_stern <= 0.0 || cfg.delta < 0.0 || cfg.delta >= 1.0) {
    return Status::kInvalidArgument;
  }
  cfg_ = cfg;
  initialised_ = true;
  return Status::kOk;
}

Vector3 WindModel::force(double speed_m_s, double angle_from_rad) const noexcept {
  if (!initialised_ || !std::isfinite(speed_m_s) || !std::isfinite(angle_from_rad)) {
    return Vector3::Zero();
  }
  const double g = wrap_to_pi(angle_from_rad);
  const double q = 0.5 * cfg_.air_density_kg_m3 * speed_m_s * speed_m_s;
  const double cd_laf = (std::fabs(g) < 0.5 * kPi) ? cfg_.cd_l_af_bow : cfg_.cd_l_af_stern;
  const double cd_l = cd_laf * cfg_.frontal_area_m2 / cfg_.lateral_area_m2;
  const double s2 = std::sin(2.0 * g);
  const double den = 1.0 - 0.5 * cfg_.delta * (1.0 - cd_l / cfg_.cd_t) * s2 * s2;
  const double x = -q * cfg_.lateral_area_m2 * cd_l * std::cos(g) / den;
  const double y = -q * cfg_.lateral_area_m2 * cfg_.cd_t * std::sin(g) / den;
  const double arm_m =
      cfg_.lateral_centroid_x_m - 0.18 * (std::fabs(g) - 0.5 * kPi) * cfg_.length_overall_m;
  return Vector3{x, y, y * arm_m};
}

}  // namespace dp::estimation
