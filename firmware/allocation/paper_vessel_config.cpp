#include "firmware/allocation/paper_vessel_config.hpp"

#include <string_view>

#include "firmware/config/allocation_paper_vessel.hpp"
#include "firmware/config/thrusters_paper_vessel.hpp"

namespace dp::allocation {

Status paper_vessel_config(AllocatorConfig& out) noexcept {
  namespace th = dp::config::thrusters_paper_vessel;
  namespace al = dp::config::allocation_paper_vessel;
  static_assert(th::thrusters_count <= kMaxThrusters, "too many thrusters in the data file");
  AllocatorConfig c;
  c.thruster_count = th::thrusters_count;
  for (std::size_t i = 0; i < th::thrusters_count; ++i) {
    ThrusterConfig& t = c.thrusters[i];
    const std::string_view type = th::thrusters_col_type[i];
    if (type == "tunnel") {
      t.type = ThrusterType::kTunnel;
    } else if (type == "main_propeller") {
      t.type = ThrusterType::kMainPropeller;
    } else if (type == "azimuth") {
      t.type = ThrusterType::kAzimuth;
    } else {
      return Status::kInvalidArgument;
    }
    t.x_m = th::thrusters_col_x_m_value[i];
    t.y_m = th::thrusters_col_y_m_value[i];
    t.direction_rad = th::thrusters_col_direction_rad_value[i];
    t.min_thrust_N = th::thrusters_col_min_thrust_N_value[i];
    t.max_thrust_N = th::thrusters_col_max_thrust_N_value[i];
    t.rate_N_per_s = th::thrusters_col_rate_N_per_s_value[i];
    t.slew_rad_per_s = th::thrusters_col_slew_rad_per_s_value[i];
    t.time_constant_s = th::thrusters_col_time_constant_s_value[i];
    t.rated_power_W = th::thrusters_col_rated_power_W_value[i];
    const double sectors = th::thrusters_col_forbidden_sector_count[i];
    if (sectors < 0.0 || sectors > 1.0) {
      return Status::kInvalidArgument;  // the data file format carries at most one sector
    }
    t.sector_count = sectors > 0.5 ? 1U : 0U;
    t.sectors[0] = ForbiddenSector{th::thrusters_col_forbidden_sector_start_rad[i],
                                   th::thrusters_col_forbidden_sector_end_rad[i]};
  }
  c.period_s = al::control_period_s_value;
  c.normalisation = Vector3{al::normalisation_surge_N_value, al::normalisation_sway_N_value,
                            al::normalisation_yaw_Nm_value};
  c.residual_eps = Vector3{al::residual_eps_surge_value, al::residual_eps_sway_value,
                           al::residual_eps_yaw_value};
  c.max_iterations = static_cast<int>(al::max_iterations_value);
  c.attainable_relative_residual = al::attainable_relative_residual_value;
  c.consequence_relative_residual = al::consequence_relative_residual_value;
  c.consequence_period_s = al::consequence_period_s_value;
  out = c;
  return Status::kOk;
}

}  // namespace dp::allocation
