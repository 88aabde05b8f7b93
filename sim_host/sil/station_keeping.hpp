// Station-keeping figures of a SIL run (issue 12's goal table), over a window from
// SilScenario::station_keeping_from_s after the engage to the end of the run:
// - total variation of the commanded generalised force per axis, sum |tau_cmd[k+1] - tau_cmd[k]|
//   / limit, per 100 s;
// - position error (horizontal distance to the setpoint the controller holds, i.e. the
//   reference-model output) and heading error, RMS and maximum, of the total motion and of the
//   low-frequency motion (north, east and heading of the truth through a zero-phase 2nd-order
//   Butterworth low-pass at lf_cutoff_hz = 0.04 Hz: the wave-frequency motion removed; the same
//   filter as tests/hil/closed_loop/closed_loop_lib.py);
// - alarm rising edges in the window, per alarm bit (an alarm standing at the window's start
//   counts as one);
// - per thruster: thrust travel (sum |change| / its largest thrust, per 100 s), azimuth travel
//   (deg per 100 s), mean |thrust| / largest thrust, and the fuel-like energy
//   E = integral of P_rated (|T| / T_max)^1.5 dt (propeller power ~ thrust^1.5; kWh).
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "firmware/allocation/thruster_config.hpp"
#include "firmware/app/alarms.hpp"
#include "sim_host/sil/run_record.hpp"
#include "sim_host/sil/sil_scenario.hpp"

namespace dp::sil {

struct ThrusterUse {
  std::string name;
  double thrust_travel_per_100s{0.0};  ///< sum |dT| / T_max per 100 s
  double azimuth_travel_deg_per_100s{0.0};
  double mean_utilisation{0.0};  ///< mean |T| / T_max
  double energy_kWh{0.0};
};

struct StationKeepingMetrics {
  double window_start_s{0.0};
  double window_end_s{0.0};
  Eigen::Vector3d tv_limits_per_100s{Eigen::Vector3d::Zero()};  ///< surge, sway, yaw
  double lf_position_rms_m{0.0}, lf_position_max_m{0.0};
  double lf_heading_rms_deg{0.0}, lf_heading_max_deg{0.0};
  double position_rms_m{0.0}, position_max_m{0.0};
  double heading_rms_deg{0.0}, heading_max_deg{0.0};
  std::array<int, app::kAlarmBits> alarm_edges{};  ///< rising edges per alarm bit in the window
  int alarm_edges_total{0};
  std::vector<ThrusterUse> thrusters;
  double energy_kWh{0.0};
  bool valid{false};  ///< false: the window is empty (the run ended before it)
};

/// 2nd-order Butterworth low-pass (bilinear, prewarped) run forward and backward, with odd
/// reflection of 3 / fc seconds at both ends (closed_loop_lib.py's butter2_lowpass_zero_phase).
/// O(n).
[[nodiscard]] std::vector<double> butter2_lowpass_zero_phase(const std::vector<double>& x,
                                                             double fs_hz, double fc_hz);

/// The figures above. `alloc` gives the thrusters' largest thrust and rated power (same order as
/// the record's thrusters). O(n * thrusters).
[[nodiscard]] StationKeepingMetrics station_keeping_metrics(
    const SilScenario& sc, const RunRecord& rec, const RunInfo& info,
    const allocation::AllocatorConfig& alloc, double lf_cutoff_hz = 0.04);

}  // namespace dp::sil
