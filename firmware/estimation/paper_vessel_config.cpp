#include "firmware/estimation/paper_vessel_config.hpp"

#include <array>

#include "firmware/config/estimation_feedforward_vessel.hpp"
#include "firmware/config/estimation_observer_model.hpp"
#include "firmware/config/estimation_paper_vessel.hpp"

namespace dp::estimation {
namespace {

namespace es = dp::config::estimation_paper_vessel;
namespace om = dp::config::estimation_observer_model;      // Table 2 model file
namespace fv = dp::config::estimation_feedforward_vessel;  // the plant's vessel file

Matrix3 matrix3(const std::array<double, 9>& v) noexcept {
  Matrix3 m;
  m << v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8];
  return m;
}

Vector3 vector3(const std::array<double, 3>& v) noexcept {
  return Vector3{v[0], v[1], v[2]};
}

MemoryPair pair(std::size_t out_dof, std::size_t in_dof, double order,
                const std::array<double, 16>& a, const std::array<double, 4>& b,
                const std::array<double, 4>& c, double d) noexcept {
  MemoryPair p;
  p.output_dof = out_dof;
  p.input_dof = in_dof;
  p.order = static_cast<std::size_t>(order);
  for (Eigen::Index i = 0; i < 4; ++i) {
    for (Eigen::Index j = 0; j < 4; ++j) {
      p.a(i, j) = a[static_cast<std::size_t>(i * 4 + j)];
    }
    p.b(i) = b[static_cast<std::size_t>(i)];
    p.c(i) = c[static_cast<std::size_t>(i)];
  }
  p.d = d;
  return p;
}

ReferenceConfig reference(double sigma, double timeout_s, double range, double frozen,
                          double jump_gate, double vote_gate, double gain,
                          double reacquire_s) noexcept {
  ReferenceConfig r;
  r.sigma = sigma;
  r.timeout_s = timeout_s;
  r.range = range;
  r.frozen_samples = static_cast<std::uint32_t>(frozen);
  r.jump_gate = jump_gate;
  r.vote_gate = vote_gate;
  r.variance_gain = gain;
  r.reacquire_s = reacquire_s;
  return r;
}

}  // namespace

Status paper_vessel_config(EstimatorConfig& out) noexcept {
  static_assert(om::M_rows == 3 && om::M_cols == 3, "M must be 3x3");
  static_assert(om::D_rows == 3 && om::D_cols == 3, "D must be 3x3");
  static_assert(fv::memory_pair_count == kMemoryPairs, "expected the 5 horizontal memory pairs");
  static_assert(es::position_lever_arm_m_value_rows <= kMaxReferences, "too many antennas");
  EstimatorConfig c;
  ObserverConfig& o = c.observer;
  o.mass = matrix3(om::M);
  o.damping = matrix3(om::D);
  o.period_s = es::period_s_value;
  o.wave_frequency_rad_s = Vector3::Constant(es::wave_peak_frequency_rad_s_value);
  o.wave_damping = Vector3::Constant(es::wave_damping_lambda_value);
  o.notch_zeta = es::notch_zeta_value;
  o.cutoff_rad_s = Vector3::Constant(es::cutoff_frequency_rad_s_value);
  o.bias_time_constant_s = vector3(es::bias_time_constant_s_value);
  o.k4_mass_normalised = vector3(es::k4_mass_normalised_value);
  o.k3_over_k4 = es::k3_over_k4_value;
  c.use_memory_in_observer = es::use_fluid_memory_in_observer_value;

  c.memory.period_s = es::period_s_value;
  c.memory.pair_count = kMemoryPairs;
  c.memory.pairs[0] = pair(0, 0, fv::memory_11_order, fv::memory_11_Ar, fv::memory_11_Br,
                           fv::memory_11_Cr, fv::memory_11_Dr);
  c.memory.pairs[1] = pair(1, 1, fv::memory_22_order, fv::memory_22_Ar, fv::memory_22_Br,
                           fv::memory_22_Cr, fv::memory_22_Dr);
  c.memory.pairs[2] = pair(1, 2, fv::memory_26_order, fv::memory_26_Ar, fv::memory_26_Br,
                           fv::memory_26_Cr, fv::memory_26_Dr);
  c.memory.pairs[3] = pair(2, 1, fv::memory_62_order, fv::memory_62_Ar, fv::memory_62_Br,
                           fv::memory_62_Cr, fv::memory_62_Dr);
  c.memory.pairs[4] = pair(2, 2, fv::memory_66_order, fv::memory_66_Ar, fv::memory_66_Br,
                           fv::memory_66_Cr, fv::memory_66_Dr);

  c.wind.frontal_area_m2 = fv::wind_frontal_area_m2;
  c.wind.lateral_area_m2 = fv::wind_lateral_area_m2;
  c.wind.lateral_centroid_x_m = fv::wind_lateral_centroid_x_m;
  c.wind.length_overall_m = fv::wind_length_overall_m;
  c.wind.air_density_kg_m3 = fv::wind_air_density_kg_m3;
  c.wind.cd_t = fv::wind_blendermann_CD_t;
  c.wind.cd_l_af_bow = fv::wind_blendermann_CD_l_AF_bow;
  c.wind.cd_l_af_stern = fv::wind_blendermann_CD_l_AF_stern;
  c.wind.delta = fv::wind_blendermann_delta;

  c.origin_lat_rad = es::origin_lat_deg_value * kRadPerDeg;
  c.origin_lon_rad = es::origin_lon_deg_value * kRadPerDeg;
  c.position_count = static_cast<std::size_t>(es::position_reference_count_value);
  c.heading_count = static_cast<std::size_t>(es::heading_count_value);
  if (c.position_count > kMaxReferences || c.heading_count > kMaxReferences ||
      c.position_count > es::position_lever_arm_m_value_rows) {
    return Status::kInvalidArgument;
  }
  for (std::size_t k = 0; k < kMaxReferences; ++k) {
    c.position[k] = reference(es::position_sigma_m_value[k], es::position_timeout_s_value,
                              es::position_range_m_value, es::position_frozen_samples_value,
                              es::position_jump_gate_m_value, es::position_vote_gate_m_value[k],
                              es::position_variance_gain_value, es::reacquire_s_value);
    c.lever_arm_m[k] =
        Vector3{es::position_lever_arm_m_value[3 * k], es::position_lever_arm_m_value[3 * k + 1],
                es::position_lever_arm_m_value[3 * k + 2]};
    // Heading range: any angle within +-2 pi as received.
    c.heading[k] = reference(es::heading_sigma_rad_value[k], es::heading_timeout_s_value, 2.0 * kPi,
                             es::heading_frozen_samples_value, es::heading_jump_gate_rad_value,
                             es::heading_vote_gate_rad_value, es::position_variance_gain_value,
                             es::reacquire_s_value);
  }
  c.position_hold_s = es::position_hold_s_value;
  c.wind_feedforward_time_constant_s = es::wind_feedforward_time_constant_s_value;
  c.slow_fix_gain_exponent = es::slow_fix_gain_exponent_value;
  out = c;
  return Status::kOk;
}

}  // namespace dp::estimation
