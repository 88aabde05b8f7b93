// The per-control-step record of a SIL run (columns), and what a run produces.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "firmware/app/alert_manager.hpp"
#include "sim_host/sil/sil_scenario.hpp"

namespace dp::sil {

using Vec3s = std::vector<Eigen::Vector3d>;

struct RunRecord {
  std::vector<double> time_s;
  Vec3s eta_true;   ///< NED [north_m, east_m, heading_rad]
  Vec3s eta_est;    ///< the controller's position/heading estimate
  Vec3s setpoint;   ///< the setpoint the controller used (raw or reference-model output)
  Vec3s tau_cmd;    ///< controller output, body [X_N, Y_N, N_Nm]
  Vec3s tau_alloc;  ///< achieved by the allocation commands, body
  Vec3s tau_plant;  ///< actual thruster forces on the hull (plant truth), body
  /// Environment loads on the hull (plant truth, body [X_N, Y_N, N_Nm]): wind, first-order
  /// waves, wave drift; the current acts through the relative velocity and is not a load here.
  Vec3s tau_wind, tau_wave1, tau_drift;
  std::vector<std::vector<double>> thruster_thrust_N;       ///< [step][thruster] command
  std::vector<std::vector<double>> thruster_direction_rad;  ///< [step][thruster] command
  /// [step][thruster] the plant's actual thrust (dpnode backend; empty for core).
  std::vector<std::vector<double>> thruster_actual_N;
  std::vector<int> saturated;         ///< controller flagged a limit active
  std::vector<int> mode;              ///< DpNode mode (0 standby, 1 DP, 2 DP degraded)
  std::vector<std::uint64_t> alarms;  ///< DpNode active alarm bits (firmware/app/alarms.hpp)
  std::vector<double> compute_ns;     ///< controller step duration (wall clock)
  std::vector<std::string> thruster_names;
  /// Every alert state change of the run, in order (dpnode backend; empty for core).
  std::vector<app::AlertChange> alert_changes;
  /// A redundant pair ([redundancy]): which instance commanded each step (0 A, 1 B; -1 none),
  /// and instance B's alert changes (alert_changes are A's).
  std::vector<int> commanding;
  std::vector<app::AlertChange> alert_changes_b;
  /// The alerts the operator panel saw rise (DpAlertEvent frames on the control bus: what the
  /// bridge is told), in order; time_ns is when the panel took the frame.
  std::vector<app::AlertChange> panel_alert_rises;
};

struct RunInfo {
  std::string backend;   ///< "dpnode" (firmware DpNode over memory buses) or "core"
  std::string estimate;  ///< where the controller's state came from
  ControllerKind controller{builtin("nmpc_paper")};
  double wall_s{0.0};
  double engaged_at_s{-1.0};  ///< first step in DP (metrics start here); -1: never
  long failed_controller_steps{0};
  long allocator_unattainable_steps{0};
  std::vector<std::string> notes;
  /// Fault timeline events (dpnode backend): what was injected when, plant time.
  struct FaultEvent {
    std::string label;  ///< "fault[0] gnss1 freeze"
    double time_s{0.0};
    bool started{true};
  };
  std::vector<FaultEvent> fault_events;
  /// The firmware's sensor address book at the end (dpnode backend; issue 14): address claims
  /// taken and moves of a NAME-bound sensor to another address.
  std::uint64_t address_claims{0U};
  std::uint64_t address_moves{0U};
  /// A redundant pair: each change of the commanding instance, and how bumpless it was.
  struct PairSwitch {
    double time_s{0.0};
    int from{-1};
    int to{-1};
    double gap_s{0.0};                   ///< since the previous one last commanded
    double max_command_step_ratio{0.0};  ///< largest change of a drive's demand (of its rating)
    double setpoint_step_m{0.0};         ///< between what the two held
    double setpoint_step_rad{0.0};
  };
  std::vector<PairSwitch> pair_switches;
  long both_active_steps{0};  ///< steps in which both running instances commanded
  long no_active_steps{0};    ///< steps, after the first command, in which none did
  /// Steps, after the engage and the panel's first DpStatus, in which it had no valid DpStatus
  /// (none within its E2E timeout, 1 s: no controller it hears is active), and the first of them
  /// (-1: none).
  long panel_status_lost_steps{0};
  double panel_status_lost_at_s{-1.0};
  std::array<std::uint64_t, 2> takeovers{};
  std::array<std::uint64_t, 2> stalls{};
  std::array<std::uint64_t, 2> peer_resyncs{};
};

}  // namespace dp::sil
