// default_node_settings(): what the DpNode config holds before a vessel package is loaded: the
// settings that do not depend on the ship (rates, reference model, timeouts, E2E, sensor checks,
// alarm delays), from firmware/config/dpfw_defaults.json (a constexpr header generated at
// configure time by toolchain/cmake/DpJsonHeader.cmake). Everything vessel-specific (model,
// tuning, thrusters, allocation, estimation, sensor addresses) comes from the package
// (firmware/vessel/vessel_package.hpp); without one the node has no thrusters and init() refuses.
#include <array>
#include <cmath>

#include "firmware/app/dp_node.hpp"
#include "firmware/config/dpfw_defaults.hpp"

namespace dp::app {

namespace {

namespace fw = dp::config::dpfw_defaults;

TimeNs seconds(double s) noexcept {
  return static_cast<TimeNs>(std::llround(s * 1e9));
}

}  // namespace

Status default_node_settings(DpNodeConfig& out) noexcept {
  DpNodeConfig c;
  c.period_ns = static_cast<TimeNs>(fw::period_ms_value) * kNsPerMs;
  c.decoder.e2e_timeout_ns = static_cast<TimeNs>(fw::e2e_timeout_ms_value) * kNsPerMs;
  c.decoder.e2e_max_delta = static_cast<std::uint8_t>(fw::e2e_max_delta_value);
  c.decoder.e2e_sync_frames = static_cast<std::uint8_t>(fw::e2e_sync_frames_value);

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
  c.redundancy.peer_timeout_ns = seconds(fw::redundancy_peer_timeout_s_value);
  c.babbler.max_frames_per_s = fw::babbler_max_frames_per_s_value;
  c.gnss_fix_max_lag_ns = seconds(fw::gnss_fix_max_lag_s_value);
  c.babbler.hold_ns = seconds(fw::alarm_hold_bus_babbler_s_value);
  c.frame_loss.max_loss_ratio = fw::frame_loss_max_ratio_value;
  c.frame_loss.window_ns = seconds(fw::frame_loss_window_s_value);
  c.frame_loss.min_frames = static_cast<std::uint32_t>(fw::frame_loss_min_frames_value);
  c.frame_loss.hold_ns = seconds(fw::alarm_hold_frame_loss_s_value);
  c.redundancy.listen_ns = seconds(fw::redundancy_listen_s_value);
  c.redundancy.state_on_sensor_bus = fw::redundancy_state_on_sensor_bus_value;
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
  c.alarm_settings.reference_rejected_hold_ns = seconds(fw::alarm_hold_reference_rejected_s_value);
  c.alarm_settings.saturation_shortfall_ratio = fw::saturation_shortfall_ratio_value;
  c.alarm_settings.consequence_ns = seconds(fw::alarm_delay_consequence_s_value);
  c.alarm_settings.standby_degraded_ns = seconds(fw::alarm_delay_standby_degraded_s_value);
  c.alarm_settings.overrun_count = static_cast<std::uint32_t>(fw::alarm_overrun_count_value);
  c.alarm_settings.overrun_window_ns = seconds(fw::alarm_overrun_window_s_value);
  c.alarm_settings.frame_auth_rejected_hold_ns =
      seconds(fw::alarm_hold_frame_auth_rejected_s_value);
  c.alarm_settings.address_conflict_hold_ns =
      seconds(fw::alarm_hold_sensor_address_conflict_s_value);
  c.alarm_settings.cause_hold_ns = seconds(fw::alarm_cause_hold_s_value);
  c.alarm_settings.bus_down_hold_ns = seconds(fw::alarm_hold_bus_down_s_value);
  c.alarm_settings.bus_error_passive_ns = seconds(fw::alarm_delay_bus_error_passive_s_value);
  c.security.verifier.window_ms =
      static_cast<std::int64_t>(std::llround(fw::auth_freshness_window_s_value * 1e3));
  c.security.verifier.pair_timeout_ns = seconds(fw::auth_pair_timeout_s_value);
  c.security.verifier.fresh_pair_ns = seconds(fw::auth_fresh_pair_s_value);
  apply_control_period(c);
  out = c;
  return Status::kOk;
}

}  // namespace dp::app
