// Wind force from the measured apparent (relative) wind with Blendermann's (1994) load
// coefficients for an offshore supply vessel (Fossen 2021, Sec. 10.1.2; MSS blendermann94.m):
//   q = 1/2 rho_a V^2,   den = 1 - delta/2 (1 - CD_l/CD_t) sin^2(2 gamma)
//   CD_l = CD_lAF(gamma) A_F / A_L, CD_lAF = bow value for |gamma| < pi/2, stern value otherwise
//   X = -q A_L CD_l cos(gamma) / den,   Y = -q A_L CD_t sin(gamma) / den,
//   N = Y x_c,  x_c = s_L - 0.18 (|gamma| - pi/2) L_oa  (centre of effort, m forward of the CO)
// gamma: direction the wind comes FROM relative to the bow, clockwise positive (wind from
// starboard pushes the ship to port: Y < 0). The signs are ours (MSS uses the angle of the
// relative velocity); the magnitudes are Blendermann's.
#pragma once

#include "firmware/estimation/types.hpp"
#include "hal/base/status.hpp"

namespace dp::estimation {

struct WindModelConfig {
  double frontal_area_m2{0.0};
  double lateral_area_m2{0.0};
  double lateral_centroid_x_m{0.0};  ///< s_L, forward of the CO
  double length_overall_m{0.0};
  double air_density_kg_m3{1.224};
  double cd_t{0.9};
  double cd_l_af_bow{0.55};
  double cd_l_af_stern{0.8};
  double delta{0.55};
};

class WindModel {
 public:
  /// kInvalidArgument unless all finite and areas, length, density, coefficients > 0 and
  /// delta in [0, 1). O(1).
  [[nodiscard]] Status init(const WindModelConfig& cfg) noexcept;
  /// Body-frame wind force [X Y N] for apparent wind speed (m/s) and angle (rad). O(1).
  [[nodiscard]] Vector3 force(double speed_m_s, double angle_from_rad) const noexcept;

 private:
  WindModelConfig cfg_{};
  bool initialised_{false};
};

}  // namespace dp::estimation
