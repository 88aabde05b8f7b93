// The DP alarm bit field (DpStatus.ActiveAlarms, bits 0-31, and ActiveAlarmsHigh, bits 32-39). One
// bit per condition; a bit is set while the condition holds (level, not edge) and every rising edge
// is counted by DpNode. The table is documented in firmware/protocol/README.md ("Alarm bits") and
// the reaction to each condition in firmware/app/README.md.
#pragma once

#include <cstddef>
#include <cstdint>

namespace dp::app {

enum class Alarm : std::uint8_t {
  kPositionRefRejected = 0,      ///< a position reference failed range/frozen/jump/vote checks
  kPositionRefLost = 1,          ///< a configured position reference timed out
  kDeadReckoning = 2,            ///< every position reference lost: the observer runs on its model
  kHeadingRefRejected = 3,       ///< a heading sensor rejected or timed out
  kHeadingLost = 4,              ///< every heading lost: heading integrated from rate of turn
  kThrusterFault = 5,            ///< a thruster reports fault or not ready
  kThrusterFeedbackLost = 6,     ///< a thruster's feedback is E2E-invalid or timed out
  kOperatorHeartbeatLost = 7,    ///< no operator heartbeat within the timeout
  kSensorBusDown = 8,            ///< sensor bus interface down or bus-off
  kControlBusDown = 9,           ///< control bus interface down, bus-off, or nothing received
  kSetpointRefused = 10,         ///< last setpoint refused (non-finite or too far): old one kept
  kSaturation = 11,              ///< a thrust limit active or the allocation unattainable
  kConsequence = 12,             ///< consequence analysis: a single failure loses position
  kConfigFault = 13,             ///< configuration rejected at init (node stays in STANDBY)
  kControllerFault = 14,         ///< controller step failed (zero demand this cycle)
  kAllocationFault = 15,         ///< allocation step failed (previous commands held)
  kEstimatorInvalid = 16,        ///< no valid estimate yet (or estimator step failed)
  kEngageRefused = 17,           ///< a DP request was refused (no valid estimate / setpoint)
  kAttitudeLost = 18,            ///< MRU roll/pitch missing: lever-arm correction without it
  kWindLost = 19,                ///< no apparent wind: wind feed-forward off
  kNoThrusterAvailable = 20,     ///< every thruster unavailable in DP (node falls to STANDBY)
  kSensorBusErrorPassive = 21,   ///< sensor bus error warning/passive
  kControlBusErrorPassive = 22,  ///< control bus error warning/passive
  kWindSensorFault = 23,        ///< anemometer implausible (spike or freeze): feed-forward held/off
  kThrusterMismatch = 24,       ///< a thruster does not follow its command: stopped until reset
  kRateOfTurnLost = 25,         ///< no rate of turn: heading dead reckoning would have no input
  kAttitudeSensorFault = 26,    ///< MRU roll/pitch spike rejected (the last good sample kept)
  kResumedAfterRestart = 27,    ///< dpfw restarted and resumed DP at the setpoint it held
  kCycleOverruns = 28,          ///< control cycles overran repeatedly (timing not kept)
  kFrameAuthRejected = 29,      ///< a secured identifier failed authentication, or was forged
  kPositionRefsDisagree = 30,   ///< two usable position references disagree: none can be voted out
  kHeadingRefsDisagree = 31,    ///< two usable heading sensors disagree: none can be voted out
  kSensorAddressConflict = 32,  ///< a sensor's address taken by an unknown NAME, or it cannot claim
  kControllerTakeover = 33,  ///< this standby took over: the other controller fell silent or faulty
  kStandbyControllerLost = 34,      ///< redundant pair: the standby controller is silent or faulty
  kBusBabbler = 35,                 ///< a node floods one identifier of a bus (a babbler)
  kStandbyControllerDegraded = 36,  ///< redundant pair: the standby is less healthy than this one
  kSensorBusFrameLoss = 37,         ///< the sensor bus loses frames (its sensors' SID sequences)
  kControlBusFrameLoss = 38,        ///< the control bus loses frames (its E2E counters)
  kControlBusSplit = 39,  ///< redundant pair: the control bus cut in two (peer and drives silent)
};

/// The alarm bits: DpStatus carries 40 (ActiveAlarms 0-31, ActiveAlarmsHigh 32-39), all taken
/// (a further alarm needs another field). Every alarm below
/// kAlarmCount has a name, a priority and a reaction.
inline constexpr std::size_t kAlarmBits = 40U;
inline constexpr std::size_t kAlarmCount = 40U;
static_assert(kAlarmCount <= kAlarmBits, "DpStatus carries kAlarmBits alarms");

/// A set of alarms, bit k = Alarm k (the DpStatus fields side by side).
using AlarmMask = std::uint64_t;

/// The bit of an alarm in the mask. O(1).
[[nodiscard]] constexpr AlarmMask alarm_bit(Alarm a) noexcept {
  return AlarmMask{1U} << static_cast<std::uint8_t>(a);
}

/// Stable short name (operator displays, logs). O(1).
[[nodiscard]] constexpr const char* alarm_name(Alarm a) noexcept {
  switch (a) {
    case Alarm::kPositionRefRejected:
      return "position_ref_rejected";
    case Alarm::kPositionRefLost:
      return "position_ref_lost";
    case Alarm::kDeadReckoning:
      return "dead_reckoning";
    case Alarm::kHeadingRefRejected:
      return "heading_ref_rejected";
    case Alarm::kHeadingLost:
      return "heading_lost";
    case Alarm::kThrusterFault:
      return "thruster_fault";
    case Alarm::kThrusterFeedbackLost:
      return "thruster_feedback_lost";
    case Alarm::kOperatorHeartbeatLost:
      return "operator_heartbeat_lost";
    case Alarm::kSensorBusDown:
      return "sensor_bus_down";
    case Alarm::kControlBusDown:
      return "control_bus_down";
    case Alarm::kSetpointRefused:
      return "setpoint_refused";
    case Alarm::kSaturation:
      return "saturation";
    case Alarm::kConsequence:
      return "consequence";
    case Alarm::kConfigFault:
      return "config_fault";
    case Alarm::kControllerFault:
      return "controller_fault";
    case Alarm::kAllocationFault:
      return "allocation_fault";
    case Alarm::kEstimatorInvalid:
      return "estimator_invalid";
    case Alarm::kEngageRefused:
      return "engage_refused";
    case Alarm::kAttitudeLost:
      return "attitude_lost";
    case Alarm::kWindLost:
      return "wind_lost";
    case Alarm::kNoThrusterAvailable:
      return "no_thruster_available";
    case Alarm::kSensorBusErrorPassive:
      return "sensor_bus_error_passive";
    case Alarm::kControlBusErrorPassive:
      return "control_bus_error_passive";
    case Alarm::kWindSensorFault:
      return "wind_sensor_fault";
    case Alarm::kThrusterMismatch:
      return "thruster_mismatch";
    case Alarm::kRateOfTurnLost:
      return "rate_of_turn_lost";
    case Alarm::kAttitudeSensorFault:
      return "attitude_sensor_fault";
    case Alarm::kResumedAfterRestart:
      return "resumed_after_restart";
    case Alarm::kCycleOverruns:
      return "cycle_overruns";
    case Alarm::kFrameAuthRejected:
      return "frame_auth_rejected";
    case Alarm::kPositionRefsDisagree:
      return "position_refs_disagree";
    case Alarm::kHeadingRefsDisagree:
      return "heading_refs_disagree";
    case Alarm::kSensorAddressConflict:
      return "sensor_address_conflict";
    case Alarm::kControllerTakeover:
      return "controller_takeover";
    case Alarm::kStandbyControllerLost:
      return "standby_controller_lost";
    case Alarm::kBusBabbler:
      return "bus_babbler";
    case Alarm::kStandbyControllerDegraded:
      return "standby_controller_degraded";
    case Alarm::kSensorBusFrameLoss:
      return "sensor_bus_frame_loss";
    case Alarm::kControlBusFrameLoss:
      return "control_bus_frame_loss";
    case Alarm::kControlBusSplit:
      return "control_bus_split";
  }
  return "unknown";
}

/// What the units of an alarm are (DpNodeTelemetry::alarm_units: bit k = unit k, counted from 0;
/// displays count from 1): "position reference", "gyro", "thruster", "frame" (a secured
/// stream, protocol::secured_identifier(); displays name the frame, alert_unit_text.hpp),
/// "sensor" (unit device x kMaxSensorUnits + unit of the sensor registry: 0-2 gnss 1-3, 3-5
/// gyro 1-3, 6 mru, 9 wind; app::sensor_unit_bit), "bus" (0 the sensor bus, 1 the control bus,
/// protocol::Bus), "controller" (a redundant pair's instance that failed or is missing or
/// degraded: 0 A, 1 B);
/// nullptr for an alarm that concerns no single unit. O(1).
[[nodiscard]] constexpr const char* alarm_unit_kind(Alarm a) noexcept {
  switch (a) {
    case Alarm::kPositionRefRejected:
    case Alarm::kPositionRefLost:
      return "position reference";
    case Alarm::kHeadingRefRejected:
      return "gyro";
    case Alarm::kThrusterFault:
    case Alarm::kThrusterFeedbackLost:
    case Alarm::kThrusterMismatch:
      return "thruster";
    case Alarm::kFrameAuthRejected:
      return "frame";
    case Alarm::kSensorAddressConflict:
      return "sensor";
    case Alarm::kBusBabbler:
      return "bus";
    case Alarm::kControllerTakeover:
    case Alarm::kStandbyControllerLost:
    case Alarm::kStandbyControllerDegraded:
      return "controller";
    default:
      return nullptr;
  }
}

/// IEC 62923-1 alert priority. An alarm needs immediate attention and acknowledgement (the
/// position or the heading is at risk, or a unit has failed); a warning needs attention and
/// acknowledgement (redundancy or a function is reduced, the ship still holds); a caution is
/// for awareness and needs no acknowledgement (an operator request was refused). The reasons
/// per alert: firmware/app/README.md, "Alert management". Values are the DBC's
/// DpAlertEvent.Priority.
enum class AlertPriority : std::uint8_t { kAlarm = 1, kWarning = 2, kCaution = 3 };

/// The priority of each alert (one table; firmware/protocol/README.md lists it). O(1).
[[nodiscard]] constexpr AlertPriority alarm_priority(Alarm a) noexcept {
  switch (a) {
    case Alarm::kDeadReckoning:
    case Alarm::kHeadingLost:
    case Alarm::kThrusterFault:
    case Alarm::kThrusterFeedbackLost:
    case Alarm::kThrusterMismatch:
    case Alarm::kControlBusDown:
    case Alarm::kSensorBusDown:
    case Alarm::kSensorBusFrameLoss:  // every function on the bus is at risk, as when it is down
    case Alarm::kControlBusFrameLoss:
    case Alarm::kControlBusSplit:  // the drives on the far side are lost to the one commanding
    case Alarm::kConsequence:
    case Alarm::kConfigFault:
    case Alarm::kControllerFault:
    case Alarm::kAllocationFault:
    case Alarm::kEstimatorInvalid:
    case Alarm::kNoThrusterAvailable:
      return AlertPriority::kAlarm;
    case Alarm::kSetpointRefused:
    case Alarm::kEngageRefused:
      return AlertPriority::kCaution;
    default:
      return AlertPriority::kWarning;
  }
}

/// The alarms that cause alarm `a` when they hold (bit field; 0: none): one fault, one alert.
/// A bus down times out everything behind it (the control bus: the thrusters' feedback, so no
/// thruster is available and the demand cannot be met, the operator panel's heartbeat, and a
/// pair's standby, silent to a node whose receive path failed), and a bus that loses frames
/// times out some of it;
/// every position reference lost
/// is dead reckoning; every gyro lost is heading lost. The alert manager does not raise a
/// consequence while one of its causes holds (it is in the cause's alert), and raises it when the
/// cause has gone and the consequence stays. O(1).
[[nodiscard]] constexpr AlarmMask alarm_causes(Alarm a) noexcept {
  // A bus that loses frames times out the same units as one that is down, a few at a time.
  const AlarmMask sensor_bus =
      alarm_bit(Alarm::kSensorBusDown) | alarm_bit(Alarm::kSensorBusFrameLoss);
  // A split loses the far side's drives, the panel there and the peer, as a bus down loses all.
  const AlarmMask control_bus = alarm_bit(Alarm::kControlBusDown) |
                                alarm_bit(Alarm::kControlBusFrameLoss) |
                                alarm_bit(Alarm::kControlBusSplit);
  switch (a) {
    case Alarm::kPositionRefRejected:
    case Alarm::kPositionRefLost:
    case Alarm::kPositionRefsDisagree:
      return alarm_bit(Alarm::kDeadReckoning) | sensor_bus;
    case Alarm::kHeadingRefRejected:
    case Alarm::kHeadingRefsDisagree:
      return alarm_bit(Alarm::kHeadingLost) | sensor_bus;
    case Alarm::kDeadReckoning:
    case Alarm::kHeadingLost:
    case Alarm::kAttitudeLost:
    case Alarm::kWindLost:
    case Alarm::kRateOfTurnLost:
      return sensor_bus;
    case Alarm::kThrusterFeedbackLost:
    case Alarm::kNoThrusterAvailable:
    case Alarm::kOperatorHeartbeatLost:
    case Alarm::kSaturation:  // no thruster to allocate to while the bus is down
      return control_bus;
    // A bus down loses every frame (and its sequences resynchronise when it is back).
    case Alarm::kSensorBusFrameLoss:
      return alarm_bit(Alarm::kSensorBusDown);
    case Alarm::kControlBusFrameLoss:
      return alarm_bit(Alarm::kControlBusDown);
    case Alarm::kStandbyControllerLost:  // the controller that failed was the other one
      // or this one's control bus: a node that hears nothing hears its standby silent
      return alarm_bit(Alarm::kControllerTakeover) | control_bus;
    case Alarm::kStandbyControllerDegraded:
      return alarm_bit(Alarm::kControllerTakeover);
    case Alarm::kConsequence:  // the drives a split took: the next failure is the split's
      return alarm_bit(Alarm::kControlBusSplit);
    default:
      return 0U;
  }
}

/// "alarm", "warning", "caution". O(1).
[[nodiscard]] constexpr const char* priority_name(AlertPriority p) noexcept {
  switch (p) {
    case AlertPriority::kAlarm:
      return "alarm";
    case AlertPriority::kWarning:
      return "warning";
    case AlertPriority::kCaution:
      return "caution";
  }
  return "unknown";
}

/// Name of bit `bit` (0..kAlarmBits - 1); "reserved" for unused bits. O(1).
[[nodiscard]] constexpr const char* alarm_bit_name(std::size_t bit) noexcept {
  return bit < kAlarmCount ? alarm_name(static_cast<Alarm>(bit)) : "reserved";
}

}  // namespace dp::app
