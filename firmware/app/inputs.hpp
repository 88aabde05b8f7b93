// Typed, timestamped inputs of one control cycle, as decoded from the buses (PX4 style: each
// message carries the HAL time it was received). Units SI, angles radians; NED/body frames as
// in the top-level README. Latitude/longitude stay in degrees as the wire carries them.
#pragma once

#include <array>
#include <cstdint>

#include "firmware/protocol/message_spec.hpp"
#include "hal/base/event_counter.hpp"
#include "hal/base/time.hpp"

namespace dp::app {

inline constexpr std::size_t kMaxPositionRefs = 3U;
inline constexpr std::size_t kMaxHeadingSensors = 3U;

/// A sample slot: the latest value and when it arrived; `fresh` is set by the decoder and
/// cleared by the consumer, so "no new data this cycle" is visible.
template <typename T>
struct Slot {
  T value{};
  TimeNs received_ns{-1};
  bool fresh{false};
  [[nodiscard]] bool ever() const noexcept { return received_ns >= 0; }
  /// A new sample arrived at t. O(1).
  void set(const T& sample, TimeNs t) noexcept {
    value = sample;
    received_ns = t;
    fresh = true;
  }
};

/// A position report (NMEA 2000 PGN 129025) as decoded: WGS-84 degrees. The estimator's input
/// estimation::PositionFix carries the same in radians with its time stamp.
struct PositionSample {
  double latitude_deg{0.0};
  double longitude_deg{0.0};
};

/// A GNSS receiver's statement of its fix (NMEA 2000 PGN 129029, issue 14).
struct GnssQuality {
  std::uint8_t method{15U};  ///< protocol::GnssMethod code (15: not available)
  bool hdop_valid{false};
  double hdop{0.0};
  bool satellites_valid{false};
  std::uint8_t satellites{0U};
  std::uint8_t integrity{0U};
  bool time_valid{false};      ///< the fix's time is stated
  double seconds_of_day{0.0};  ///< when the fix was taken, UTC time of day (GNSS time)
};

struct HeadingSample {
  double heading_rad{0.0};  ///< clockwise from north, [0, 2 pi)
  bool magnetic{false};     ///< PGN 127250 reference 1; the firmware uses true headings only
};

struct RateOfTurnSample {
  double rate_rad_s{0.0};  ///< positive turning to starboard
};

struct AttitudeSample {
  double roll_rad{0.0};
  double pitch_rad{0.0};
  double yaw_rad{0.0};
};

enum class WindReference : std::uint8_t {
  kTrueNorth = 0,
  kMagnetic = 1,
  kApparent = 2,
  kTrueBoat = 3,
  kTrueWater = 4
};

struct WindSample {
  double speed_m_s{0.0};
  double angle_rad{0.0};  ///< direction the wind comes from, relative to `reference`
  WindReference reference{WindReference::kApparent};
};

struct ThrusterFeedback {
  bool ready{false};
  bool fault{false};
  double thrust_ratio{0.0};  ///< actual thrust over rated thrust, -1..1
  double azimuth_rad{0.0};
  double speed_rpm{0.0};
};

/// kResetThrusters: the operator's reset of latched thruster mismatches (thruster_monitor.hpp).
enum class ModeRequest : std::uint8_t {
  kNoChange = 0,
  kStandby = 1,
  kDynamicPositioning = 2,
  kResetThrusters = 3
};

struct OperatorCommand {
  ModeRequest mode{ModeRequest::kNoChange};
  double north_m{0.0};
  double east_m{0.0};
  double heading_rad{0.0};
};

/// The operator acknowledges one alert (alarm bit, unit; unit 0xFF: every unit of it) or, with
/// `all`, every unacknowledged alert (AlertAcknowledge, firmware/app/alert_manager.hpp).
struct AlertAcknowledgement {
  bool all{false};
  std::uint8_t alarm_bit{0U};
  std::uint8_t unit{0xFFU};
};

/// Acknowledgements kept between two cycles (a panel sends one per 100 ms; more is counted).
inline constexpr std::size_t kMaxAlertAcksPerCycle = 4U;

/// Values are the DBC's DpRedundancyA/B.Role.
enum class RedundancyRole : std::uint8_t { kListening = 0, kStandby = 1, kActive = 2 };

[[nodiscard]] constexpr const char* role_name(RedundancyRole r) noexcept {
  switch (r) {
    case RedundancyRole::kListening:
      return "listening";
    case RedundancyRole::kStandby:
      return "standby";
    case RedundancyRole::kActive:
      return "active";
  }
  return "unknown";
}

/// How well a controller of a redundant pair could hold the ship now (DpRedundancy Health). The
/// healthier one of two commands, so a standby with every reference takes over from an active
/// one that lost its own (its sensor bus interface down: dead reckoning).
enum class RedundancyHealth : std::uint8_t {
  kUnable = 0,    ///< no valid estimate, controller or allocation failed, control bus down, or
                  ///< no thruster available
  kDegraded = 1,  ///< able, in the conditions of DP degraded (mode_logic.hpp)
  kFull = 2,
};

[[nodiscard]] constexpr const char* health_name(RedundancyHealth h) noexcept {
  switch (h) {
    case RedundancyHealth::kUnable:
      return "unable";
    case RedundancyHealth::kDegraded:
      return "degraded";
    case RedundancyHealth::kFull:
      return "full";
  }
  return "unknown";
}

/// The peer's state as its DpRedundancy frame carries it (verified by its authenticator).
struct PeerState {
  RedundancyRole role{RedundancyRole::kListening};
  RedundancyHealth health{RedundancyHealth::kUnable};
  bool engaged{false};
  double setpoint_north_m{0.0};
  double setpoint_east_m{0.0};
  double setpoint_heading_rad{0.0};
};

/// The local NED origin the active controller of a pair holds (DpDatum), degrees.
struct DatumSample {
  double latitude_deg{0.0};
  double longitude_deg{0.0};
};

/// Everything the decoder fills in; owned by the application, reused every cycle.
struct Inputs {
  std::array<Slot<PositionSample>, kMaxPositionRefs> position{};
  std::array<Slot<GnssQuality>, kMaxPositionRefs> gnss_quality{};  ///< per GNSS unit
  std::array<Slot<HeadingSample>, kMaxHeadingSensors> heading{};
  std::array<Slot<RateOfTurnSample>, kMaxHeadingSensors> rate_of_turn{};
  Slot<AttitudeSample> attitude{};
  Slot<WindSample> wind{};
  std::array<Slot<ThrusterFeedback>, dp::kMaxThrusters> thruster{};
  Slot<OperatorCommand> operator_command{};
  /// Acknowledgements received since the last cycle took them (the consumer sets the count to 0).
  std::array<AlertAcknowledgement, kMaxAlertAcksPerCycle> alert_acks{};
  std::size_t alert_ack_count{0U};
  /// Latest CiA 301 heartbeat per node id (0..127): state byte and time.
  std::array<Slot<std::uint8_t>, 128> heartbeat{};
  /// A redundant pair (redundancy.hpp): the peer's verified state, and the datum the active one
  /// sends (DpDatum; taken only in a pair).
  Slot<PeerState> peer{};
  /// The peer's state from the second path, the sensor bus (RedundancyConfig::state_on_sensor_bus).
  Slot<PeerState> peer_via_sensor{};
  Slot<DatumSample> peer_datum{};
};

}  // namespace dp::app
