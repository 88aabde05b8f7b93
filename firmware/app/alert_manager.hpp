// AlertManager: alarm bits (levels recomputed every cycle) turned into alerts as an operator
// expects them (IEC 62923-1 bridge alert management): one alert per alarm and unit, with a
// priority (alarm, warning, caution: alarm_priority()), the time it rose, and a state that
// stays latched until the operator acknowledges it:
//
//   normal --raise--> active-unacknowledged --ack--> active-acknowledged --clear--> normal
//                          |  ^                                ^
//                     clear|  |raise again                     |raise again (stays)
//                          v  |
//                   rectified-unacknowledged --ack--> normal
//
// A caution needs no acknowledgement: it goes normal -> active-acknowledged -> normal. Every
// state change is an AlertChange with a sequence number in a ring that readers (the bus
// encoder, dpfw's log) follow with their own cursor; a reader that falls more than the ring
// behind is told how many it lost. No heap; each function states its complexity.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "firmware/app/alarms.hpp"
#include "firmware/app/inputs.hpp"
#include "firmware/app/sensor_registry.hpp"
#include "firmware/protocol/message_spec.hpp"
#include "hal/base/event_counter.hpp"
#include "hal/base/time.hpp"

namespace dp::app {

/// Values are the DBC's DpAlertEvent.State.
enum class AlertState : std::uint8_t {
  kNormal = 0,
  kActiveUnacknowledged = 1,
  kActiveAcknowledged = 2,  ///< for a caution: active (nothing to acknowledge)
  kRectifiedUnacknowledged = 3,
};

/// "normal", "active-unacknowledged", ... O(1).
[[nodiscard]] constexpr const char* alert_state_name(AlertState s) noexcept {
  switch (s) {
    case AlertState::kNormal:
      return "normal";
    case AlertState::kActiveUnacknowledged:
      return "active-unacknowledged";
    case AlertState::kActiveAcknowledged:
      return "active-acknowledged";
    case AlertState::kRectifiedUnacknowledged:
      return "rectified-unacknowledged";
  }
  return "unknown";
}

/// The unit of an alert of no unit (wire value of DpAlertEvent.Unit).
inline constexpr std::uint8_t kNoAlertUnit = 0xFFU;

/// How many units an alarm can name: the capacity of its unit kind (alarm_unit_kind()), 1 for
/// an alarm of no unit. O(1).
[[nodiscard]] constexpr std::size_t alert_unit_capacity(Alarm a) noexcept {
  switch (a) {
    case Alarm::kPositionRefRejected:
    case Alarm::kPositionRefLost:
      return kMaxPositionRefs;
    case Alarm::kHeadingRefRejected:
      return kMaxHeadingSensors;
    case Alarm::kThrusterFault:
    case Alarm::kThrusterFeedbackLost:
    case Alarm::kThrusterMismatch:
      return dp::kMaxThrusters;
    case Alarm::kFrameAuthRejected:
      return protocol::kSecuredStreams;
    case Alarm::kSensorAddressConflict:
      return kMaxSensorUnitBits;
    case Alarm::kBusBabbler:          // the sensor bus, the control bus
    case Alarm::kControllerTakeover:  // a redundant pair's A, B
    case Alarm::kStandbyControllerLost:
    case Alarm::kStandbyControllerDegraded:
      return 2U;
    default:
      return 1U;
  }
}

/// Index of each alarm's first alert in the table (the units of each alarm are contiguous, in
/// alarm order); entry kAlarmCount is the table's size.
inline constexpr std::array<std::size_t, kAlarmCount + 1U> kAlertBase = [] {
  std::array<std::size_t, kAlarmCount + 1U> out{};
  for (std::size_t b = 0U; b < kAlarmCount; ++b) {
    out[b + 1U] = out[b] + alert_unit_capacity(static_cast<Alarm>(b));
  }
  return out;
}();

/// Every (alarm, unit) pair: the size of the alert table.
inline constexpr std::size_t kAlertInstances = kAlertBase[kAlarmCount];

/// The table index of alert (alarm, unit); unit is ignored for an alarm of no unit.
/// kAlertInstances for a unit beyond the alarm's capacity or an alarm beyond kAlarmCount. O(1).
[[nodiscard]] constexpr std::size_t alert_index(std::size_t alarm_bit, std::size_t unit) noexcept {
  if (alarm_bit >= kAlarmCount) {
    return kAlertInstances;
  }
  const auto a = static_cast<Alarm>(alarm_bit);
  if (alarm_unit_kind(a) == nullptr) {
    unit = 0U;
  }
  return unit < alert_unit_capacity(a) ? kAlertBase[alarm_bit] + unit : kAlertInstances;
}

/// One state change of one alert.
struct AlertChange {
  std::uint32_t sequence{0U};  ///< 1, 2, ... in the order of the changes
  Alarm alarm{Alarm::kPositionRefRejected};
  std::uint8_t unit{kNoAlertUnit};  ///< 0-based; kNoAlertUnit for an alarm of no unit
  AlertState state{AlertState::kNormal};
  AlertState previous{AlertState::kNormal};  ///< the state before this change
  AlertPriority priority{AlertPriority::kWarning};
  TimeNs time_ns{0};  ///< when the change happened (HAL clock)
};

/// An alert's present state.
struct AlertRecord {
  AlertState state{AlertState::kNormal};
  bool condition{false};     ///< the alarm's condition this cycle
  TimeNs raised_ns{-1};      ///< last rise of the condition, -1 never
  std::uint32_t raises{0U};  ///< rises of the condition (a re-rise while latched included)
  bool inhibited{false};     ///< its condition was present inside the start-up window
  bool aggregated{false};    ///< its condition rose while a cause held: in the cause's alert
};

struct AlertCounters {
  EventCounter raises;        ///< normal/rectified -> active-unacknowledged (and caution rises)
  EventCounter acknowledged;  ///< alerts acknowledged by the operator
  EventCounter ack_ignored;   ///< acknowledgements that found nothing to acknowledge
  EventCounter ack_unknown;   ///< acknowledgements naming no alert (bad id or unit)
  EventCounter startup_inhibited;  ///< conditions that rose inside the start-up window (not alerts)
  EventCounter aggregated;  ///< consequences that rose while their cause held (alarm_causes())
};

class AlertManager {
 public:
  /// Capacity of the change ring (a power of two).
  static constexpr std::size_t kChangeRing = 128U;

  /// Back to every alert normal, no changes. Conditions present in the first
  /// `startup_inhibit_ns` after the first update() are not alerts (an input that has not had its
  /// timeout to arrive yet is not a fault: a start-up flood is noise to the operator); one still
  /// present after the window raises then. Counted in startup_inhibited. A cause counts as
  /// holding for `cause_hold_ns` after it cleared (below). O(instances).
  void reset(TimeNs startup_inhibit_ns = 0, TimeNs cause_hold_ns = 0) noexcept;
  /// The start-up window again from now, after the node stalled (its inputs' ages were measured
  /// across its own gap: they need their timeouts to arrive again). Alerts standing stay; the
  /// alarms in `exempt` (the stall's own) rise at once. O(1).
  void restart_inhibit(TimeNs now_ns, AlarmMask exempt) noexcept;

  /// This cycle's conditions: `alarms` (bit field, alarms.hpp) and, for the alarms of a unit
  /// kind, `units[alarm]` (bit k = unit k). Raises, rectifies and clears alerts. A condition
  /// that rises while one of its causes holds (alarm_causes(), this cycle's `alarms`, or a cause
  /// that cleared less than cause_hold_ns ago: the inputs behind a bus that came back need their
  /// first frames and checks) is not raised but counted in `aggregated`; if it outlasts its
  /// causes and that hold it raises then. O(instances).
  void update(AlarmMask alarms, const std::array<std::uint32_t, kAlarmCount>& units,
              TimeNs now_ns) noexcept;

  /// The operator acknowledges one alert (unit kNoAlertUnit for an alarm of no unit, or for
  /// every unit of an alarm of units). Returns the number acknowledged; 0 counts ack_ignored
  /// (nothing unacknowledged) or ack_unknown (no such alert). O(units of the alarm).
  std::size_t acknowledge(std::uint8_t alarm_bit, std::uint8_t unit, TimeNs now_ns) noexcept;
  /// Every unacknowledged alert. O(instances).
  std::size_t acknowledge_all(TimeNs now_ns) noexcept;

  /// The alert (alarm, unit); unit is ignored for an alarm of no unit. nullptr for a unit beyond
  /// the alarm's capacity. O(1).
  [[nodiscard]] const AlertRecord* record(Alarm a, std::size_t unit) const noexcept;
  /// True if an alert of priority p is unacknowledged (active or rectified). O(1).
  [[nodiscard]] bool unacknowledged(AlertPriority p) const noexcept;
  /// Alerts not normal. O(1).
  [[nodiscard]] std::size_t standing() const noexcept { return standing_; }

  /// Sequence number of the newest change (0: none yet). O(1).
  [[nodiscard]] std::uint32_t latest_sequence() const noexcept { return sequence_; }
  /// Copies the changes after `cursor` into `out` (oldest first, at most out.size()) and moves
  /// `cursor` to the last one copied. Changes already overwritten in the ring are skipped and
  /// added to `lost`. O(out.size()).
  std::size_t read_changes(std::uint32_t& cursor, std::span<AlertChange> out,
                           std::uint32_t& lost) const noexcept;
  /// The next alert that is not normal after table index `cursor` (round robin, for the cyclic
  /// repetition on the bus), as a change with sequence 0; false if every alert is normal.
  /// O(instances).
  [[nodiscard]] bool next_standing(std::size_t& cursor, AlertChange& out) const noexcept;

  [[nodiscard]] const AlertCounters& counters() const noexcept { return counters_; }

 private:
  void change(std::size_t index, AlertState to, TimeNs now_ns) noexcept;
  void ack_index(std::size_t index, TimeNs now_ns, std::size_t& done) noexcept;

  std::array<AlertRecord, kAlertInstances> records_{};
  std::array<AlertChange, kChangeRing> ring_{};
  std::uint32_t sequence_{0U};
  std::size_t standing_{0U};
  TimeNs startup_inhibit_ns_{0};
  AlarmMask inhibit_exempt_{0U};
  TimeNs cause_hold_ns_{0};
  TimeNs started_ns_{-1};  ///< time of the first update(), -1 before
  /// Per alarm bit, the last update() in which it was on (-1: never): the cause hold.
  std::array<TimeNs, kAlarmCount> last_on_ns_{};
  /// Unacknowledged alerts per priority (index AlertPriority value).
  std::array<std::size_t, 4> unacked_{};
  AlertCounters counters_{};
};

}  // namespace dp::app
