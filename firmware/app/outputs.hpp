// Typed outputs of one control cycle, before encoding (see frame_encoder.hpp).
#pragma once

#include <array>
#include <cstdint>

#include "firmware/app/inputs.hpp"
#include "firmware/protocol/message_spec.hpp"

namespace dp::app {

struct ThrusterCommand {
  bool enable{false};
  double demand_ratio{0.0};  ///< thrust over rated thrust, -1..1
  double azimuth_rad{0.0};   ///< [0, 2 pi); ignored by fixed thrusters
};

enum class DpMode : std::uint8_t { kStandby = 0, kDynamicPositioning = 1, kDpDegraded = 2 };

enum class ConsequenceState : std::uint8_t { kNotEvaluated = 0, kOk = 1, kAlarm = 2 };

/// What dpfw did with the last OperatorCommand it took (DpStatus.CommandOutcome, issue 16).
enum class CommandOutcome : std::uint8_t {
  kNone = 0,              ///< no command since start
  kAccepted = 1,          ///< taken (or the setpoint it repeats is held)
  kRefusedTooFar = 2,     ///< setpoint farther than setpoint_max_distance_m from the estimate
  kRefusedEngage = 3,     ///< DP request refused (no valid estimate or no thruster)
  kIgnoredInStandby = 4,  ///< a setpoint without a DP request while in STANDBY
};

[[nodiscard]] constexpr const char* to_string(CommandOutcome o) noexcept {
  switch (o) {
    case CommandOutcome::kNone:
      return "none";
    case CommandOutcome::kAccepted:
      return "accepted";
    case CommandOutcome::kRefusedTooFar:
      return "refused: setpoint too far from the estimate";
    case CommandOutcome::kRefusedEngage:
      return "refused: DP cannot engage (no valid estimate or no thruster)";
    case CommandOutcome::kIgnoredInStandby:
      return "ignored: a setpoint in STANDBY needs the DP request";
  }
  return "unknown";
}

struct DpStatus {
  DpMode mode{DpMode::kStandby};
  std::uint64_t active_alarms{0U};  ///< AlarmMask: bit field, see firmware/app/alarms.hpp
  bool saturated_surge{false};
  bool saturated_sway{false};
  bool saturated_yaw{false};
  ConsequenceState consequence{ConsequenceState::kNotEvaluated};
  bool alarm_unacknowledged{false};    ///< an alert of priority alarm awaits acknowledgement
  bool warning_unacknowledged{false};  ///< an alert of priority warning awaits acknowledgement
};

/// DpCommandEcho: what dpfw did with the operator command it took this cycle; `freshness` (the
/// low 32 bits of the command's authenticated freshness value) names the command.
struct CommandEchoReport {
  CommandOutcome outcome{CommandOutcome::kNone};
  ModeRequest mode{ModeRequest::kNoChange};
  std::uint32_t freshness{0U};
};

/// The setpoint dpfw holds (DpSetpoint): NED of the datum [m], heading clockwise from north.
/// A redundant pair's state (DpRedundancyA/B, redundancy.hpp): what this node sends is what its
/// peer decodes.
using RedundancyReport = PeerState;

struct SetpointReport {
  double north_m{0.0};
  double east_m{0.0};
  double heading_rad{0.0};
};

struct EstimateReport {
  double north_m{0.0};
  double east_m{0.0};
  double heading_rad{0.0};
  double surge_m_s{0.0};
  double sway_m_s{0.0};
};

/// DpEnvironment: the observer's bias, the environmental force the wind feed-forward does not
/// explain (current, wave drift, model error), NED [N N N m]; valid once the observer runs.
struct EnvironmentReport {
  bool valid{false};
  double bias_north_N{0.0};
  double bias_east_N{0.0};
  double bias_yaw_Nm{0.0};
};

/// DpDatum: the local NED origin in force (issue 14), on the 1e-5 deg grid the frame carries
/// exactly (estimation::kDatumGridDeg), and whether it follows the ship in STANDBY.
struct DatumReport {
  double latitude_deg{0.0};
  double longitude_deg{0.0};
  bool follows{false};
};

struct CycleStatsReport {
  double cycle_time_p99_us{0.0};
  double lateness_p99_us{0.0};
  std::uint32_t overruns{0U};
  /// Control periods the loop skipped after its overruns (LoopTimer re-phases instead of
  /// bursting): a stall of N periods is one overrun and about N slips.
  std::uint32_t slips{0U};
};

struct Outputs {
  std::array<ThrusterCommand, dp::kMaxThrusters> thruster{};
  DpStatus status{};
  EstimateReport estimate{};
  CycleStatsReport cycle{};
  SetpointReport setpoint{};
  EnvironmentReport environment{};
  DatumReport datum{};
  bool datum_moved{false};    ///< the datum moved this cycle: DpDatum goes out now
  bool command_taken{false};  ///< this cycle took an operator command: send the echo
  CommandEchoReport command_echo{};
  RedundancyReport redundancy{};  ///< a redundant pair: sent every cycle, whatever the role
};

}  // namespace dp::app
