// paper_vessel_node_config(): the DpNode default from the compiled-in data files (constexpr
// headers generated at configure time by toolchain/cmake/DpJsonHeader.cmake):
//   control model      firmware/config/vessels/northern_clipper_3dof.json (paper Table 2)
//   NMPC / PID         firmware/config/controllers/nmpc_ship.json (the paper's law with the
//                      station-keeping tuning; nmpc_paper.json keeps the paper's),
//                      pid_baseline.json
//   limits             nmpc_ship.json generalized_force_limits (paper Table 3)
//   estimator          estimation::paper_vessel_config (estimation_paper_vessel.json)
//   allocator          allocation::paper_vessel_config (thrusters/allocation_paper_vessel.json)
//   addresses, rates, reference model, timeouts: firmware/config/dpfw_paper_vessel.json
#include <array>
#include <cmath>

#include "firmware/allocation/paper_vessel_config.hpp"
#include "firmware/app/dp_node.hpp"
#include "firmware/config/dpfw_paper_vessel.hpp"
#include "firmware/config/nmpc_ship.hpp"
#include "firmware/config/northern_clipper_3dof.hpp"
#include "firmware/config/pid_baseline.hpp"
#include "firmware/estimation/paper_vessel_config.hpp"

namespace dp::app {

namespace {

namespace vessel = dp::config::northern_clipper_3dof;
namespace nmpc = dp::config::nmpc_ship;  // the station-keeping default (issue 12)
namespace pid = dp::config::pid_baseline;
namespace fw = dp::config::dpfw_paper_vessel;

dp::Matrix3 matrix3(const std::array<double, 9>& v) noexcept {
  dp::Matrix3 m;
  m << v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8];
  return m;
}

dp::Vector3 vector3(const std::array<double, 3>& v) noexcept {
  return dp::Vector3{v[0], v[1], v[2]};
}

std::uint8_t address(double v) noexcept {
  return static_cast<std::uint8_t>(v);
}

TimeNs seconds(double s) noexcept {
  return static_cast<TimeNs>(std::llround(s * 1e9));
}

}  // namespace

Status paper_vessel_node_config(DpNodeConfig& out) noexcept {
  static_assert(vessel::M_rows == 3 && vessel::M_cols == 3, "M must be 3x3");
  static_assert(vessel::D_rows == 3 && vessel::D_cols == 3, "D must be 3x3");
  static_assert(nmpc::taylor_order_N == 3.0, "DpNode runs the order-3 NMPC");
  static_assert(nmpc::mode == "paper" || nmpc::mode == "constrained", "NMPC mode");
  DpNodeConfig c;
  c.period_ns = static_cast<TimeNs>(fw::period_ms_value) * kNsPerMs;
  if (estimation::paper_vessel_config(c.estimator) != Status::kOk ||
      allocation::paper_vessel_config(c.allocator) != Status::kOk) {
    return Status::kInvalidArgument;
  }
  // Sensor source addresses and E2E settings.
  for (std::size_t k = 0U; k < kMaxPositionRefs; ++k) {
    c.decoder.sources[kGnssDevice][k] = address(fw::gnss_sources_value[k]);
    c.decoder.sources[kGyroDevice][k] = address(fw::gyro_sources_value[k]);
  }
  c.decoder.sources[kMruDevice][0] = address(fw::mru_source_value);
  c.decoder.sources[kWindDevice][0] = address(fw::wind_source_value);
  c.decoder.thruster_count = c.allocator.thruster_count;
  c.decoder.e2e_timeout_ns = static_cast<TimeNs>(fw::e2e_timeout_ms_value) * kNsPerMs;
  c.decoder.e2e_max_delta = static_cast<std::uint8_t>(fw::e2e_max_delta_value);
  c.decoder.e2e_sync_frames = static_cast<std::uint8_t>(fw::e2e_sync_frames_value);

  // Control model (Table 2) and controllers.
  c.model_mass = matrix3(vessel::M);
  c.model_damping = matrix3(vessel::D);
  c.controller_kind = nmpc::mode == "paper" ? builtin_controller("nmpc_paper")
                                            : builtin_controller("nmpc_constrained");
  c.nmpc.horizon_s = nmpc::T_s;
  c.nmpc.axis_horizon_s = vector3(nmpc::axis_horizon_s);
  c.demand_filter_time_constant_s = vector3(nmpc::demand_filter_time_constant_s);
  c.nmpc.lambda1 = nmpc::lambda1;
  c.nmpc.lambda2 = nmpc::lambda2;
  c.nmpc.lambda3 = nmpc::lambda3;
  c.nmpc.output_weight = vector3(nmpc::output_weight);
  c.limits.max_abs =
      dp::Vector3{nmpc::generalized_force_limits_surge_N, nmpc::generalized_force_limits_sway_N,
                  nmpc::generalized_force_limits_yaw_Nm};
  c.pid.natural_frequency_radps = vector3(pid::natural_frequency_radps);
  c.pid.damping_ratio = vector3(pid::damping_ratio);
  c.pid.ki_ratio = pid::ki_ratio;

  // Setpoint reference model and loss timeouts.
  c.setpoint.raw_step = fw::setpoint_raw_step_value;
  c.setpoint.natural_frequency_rad_s = fw::setpoint_natural_frequency_rad_s_value;
  c.setpoint.damping = fw::setpoint_damping_value;
  c.setpoint.max_speed_m_s = fw::setpoint_max_speed_m_s_value;
  c.setpoint.max_yaw_rate_rad_s = fw::setpoint_max_yaw_rate_rad_s_value;
  c.setpoint.max_distance_m = fw::setpoint_max_distance_m_value;
  c.timeouts.operator_heartbeat_ns = seconds(fw::timeout_operator_heartbeat_s_value);
  c.timeouts.thruster_feedback_ns = seconds(fw::timeout_thruster_feedback_s_value);
  c.timeouts.rate_of_turn_ns = seconds(fw::timeout_rate_of_turn_s_value);
  c.timeouts.attitude_ns = seconds(fw::timeout_attitude_s_value);
  c.timeouts.wind_ns = seconds(fw::timeout_wind_s_value);
  c.timeouts.no_thruster_grace_ns = seconds(fw::no_thruster_grace_s_value);
  c.timeouts.setpoint_alarm_hold_ns = seconds(fw::setpoint_alarm_hold_s_value);
  c.timeouts.resume_window_ns = seconds(fw::resume_window_s_value);
  c.timeouts.resume_timeout_ns = seconds(fw::resume_timeout_s_value);
  c.wind_check.max_step_m_s = fw::wind_check_max_step_m_s_value;
  c.wind_check.max_rejected_in_row =
      static_cast<std::uint32_t>(fw::wind_check_max_rejected_in_row_value);
  c.wind_check.freeze_samples = static_cast<std::uint32_t>(fw::wind_check_freeze_samples_value);
  c.wind_check.fault_hold_ns = seconds(fw::wind_check_fault_hold_s_value);
  c.attitude_check.max_rate_rad_s = fw::attitude_check_max_rate_rad_s_value;
  c.attitude_check.margin_rad = fw::attitude_check_margin_rad_value;
  c.attitude_check.max_rejected_in_row =
      static_cast<std::uint32_t>(fw::attitude_check_max_rejected_in_row_value);
  c.attitude_check.fault_hold_ns = seconds(fw::attitude_check_fault_hold_s_value);
  c.thruster_monitor.thrust_tolerance_ratio = fw::thruster_monitor_thrust_tolerance_ratio_value;
  c.thruster_monitor.time_constant_spread = fw::thruster_monitor_time_constant_spread_value;
  c.thruster_monitor.azimuth_tolerance_rad = fw::thruster_monitor_azimuth_tolerance_rad_value;
  c.thruster_monitor.hold_ns = seconds(fw::thruster_monitor_hold_s_value);
  c.thruster_monitor.freeze_ns = seconds(fw::thruster_monitor_freeze_s_value);
  c.thruster_monitor.freeze_span_ratio = fw::thruster_monitor_freeze_span_ratio_value;
  c.alarm_settings.saturation_ns = seconds(fw::alarm_delay_saturation_s_value);
  c.alarm_settings.reference_rejected_ns = seconds(fw::alarm_delay_reference_rejected_s_value);
  c.alarm_settings.saturation_shortfall_ratio = fw::saturation_shortfall_ratio_value;
  c.alarm_settings.consequence_ns = seconds(fw::alarm_delay_consequence_s_value);
  c.alarm_settings.overrun_count = static_cast<std::uint32_t>(fw::alarm_overrun_count_value);
  c.alarm_settings.overrun_window_ns = seconds(fw::alarm_overrun_window_s_value);
  apply_control_period(c);  // the data files say 0.1 s too; period_ms is the one that counts
  out = c;
  return Status::kOk;
}

}  // namespace dp::app
