// MessageSpec and the message table: every frame either bus carries. Layouts mirror
// firmware/protocol/dp_can.dbc, the source of truth; tests/unit/protocol/dbc_match_test.cpp
// parses the DBC and fails if the two differ in any message or signal.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "firmware/common/capacity.hpp"
#include "firmware/protocol/signal_spec.hpp"

namespace dp::protocol {

enum class Bus : std::uint8_t { kSensor, kControl };

/// The bus of index b (0 sensor, 1 control: the order of every per-bus array), and its name
/// in logs ("sensor", "control"). O(1).
[[nodiscard]] constexpr Bus bus_of_index(std::size_t b) noexcept {
  return b == 0U ? Bus::kSensor : Bus::kControl;
}
[[nodiscard]] constexpr const char* bus_name(Bus b) noexcept {
  return b == Bus::kSensor ? "sensor" : "control";
}

struct MessageSpec {
  const char* name;
  std::uint32_t id;  ///< As in the DBC, without the extended flag (bit 31).
  bool extended;
  std::uint8_t dlc;
  Bus bus;
  bool e2e;  ///< Carries Crc (byte 0) and Counter (byte 1, bits 0-3).
  std::uint16_t cycle_time_ms;
  std::span<const SignalSpec> signals;

  /// The signal named `name`, or nullptr. O(signals).
  [[nodiscard]] const SignalSpec* signal(const char* signal_name) const noexcept;
};

/// All messages of both buses. O(1).
[[nodiscard]] std::span<const MessageSpec> all_messages() noexcept;

/// Message by name, or nullptr. O(messages).
[[nodiscard]] const MessageSpec* find_message(const char* name) noexcept;

/// NMEA 2000 identifiers (29 bit): bits 28-26 priority, 25 reserved, 24 data page, 23-16 PF,
/// 15-8 PS, 7-0 source address. PF >= 240: PGN = DP<<16 | PF<<8 | PS (broadcast); PF < 240:
/// PS is the destination address and PGN = DP<<16 | PF<<8.
struct Nmea2000Id {
  std::uint8_t priority;
  std::uint32_t pgn;
  std::uint8_t source;
  std::uint8_t destination;  ///< 0xFF for broadcast PGNs
};
[[nodiscard]] Nmea2000Id parse_nmea2000_id(std::uint32_t id29) noexcept;
[[nodiscard]] std::uint32_t make_nmea2000_id(std::uint8_t priority, std::uint32_t pgn,
                                             std::uint8_t source) noexcept;

/// Finds the message a received frame is: by PGN for the sensor bus (any priority and source),
/// by exact identifier for the control bus. nullptr if the frame is not in the table. O(messages).
[[nodiscard]] const MessageSpec* match_frame(std::uint32_t id, bool extended) noexcept;

// PGNs of the sensor bus (canboat docs/canboat.json).
inline constexpr std::uint32_t kPgnPositionRapid = 129025U;
inline constexpr std::uint32_t kPgnVesselHeading = 127250U;
inline constexpr std::uint32_t kPgnRateOfTurn = 127251U;
inline constexpr std::uint32_t kPgnAttitude = 127257U;
inline constexpr std::uint32_t kPgnWindData = 130306U;
/// GNSS Position Data, a fast packet (fast_packet.hpp, gnss_position_data.hpp; issue 14).
inline constexpr std::uint32_t kPgnGnssPositionData = 129029U;

// Control-bus identifiers (11 bit).
inline constexpr std::uint32_t kIdOperatorCommand = 0x100U;
inline constexpr std::uint32_t kIdAlertAcknowledge = 0x101U;      ///< operator acknowledges alerts
inline constexpr std::uint32_t kIdThrusterCommandBase = 0x110U;   ///< + thruster index 0..7
inline constexpr std::uint32_t kIdThrusterFeedbackBase = 0x120U;  ///< + thruster index 0..7
inline constexpr std::uint32_t kIdDpStatus = 0x180U;
inline constexpr std::uint32_t kIdDpEstimatePosition = 0x181U;
inline constexpr std::uint32_t kIdDpEstimateMotion = 0x182U;
inline constexpr std::uint32_t kIdDpCycleStats = 0x183U;
inline constexpr std::uint32_t kIdDpVersion = 0x185U;      ///< dpfw's version and commit, 1 Hz
inline constexpr std::uint32_t kIdDpAlertEvent = 0x184U;   ///< alert state changes + repetition
inline constexpr std::uint32_t kIdDpSetpoint = 0x186U;     ///< the setpoint dpfw holds (echo)
inline constexpr std::uint32_t kIdDpCommandEcho = 0x187U;  ///< outcome of an operator command
/// The observer's environmental force (bias), 1 Hz: the operator station's current arrow.
inline constexpr std::uint32_t kIdDpEnvironment = 0x188U;
/// The local NED origin in force (issue 14), 1 Hz and when it moves: a panel converts
/// latitude/longitude setpoints with it.
inline constexpr std::uint32_t kIdDpDatum = 0x189U;
/// A redundant pair's controller state (issue 13, firmware/app/redundancy.hpp), one identifier
/// per instance (A, B), 10 Hz, authenticated with dpfw's key: which one commands the drives.
inline constexpr std::uint32_t kIdDpRedundancyBase = 0x18AU;  ///< + instance 0 (A), 1 (B)
inline constexpr std::size_t kRedundancyInstances = 2U;
static_assert(kIdDpCommandEcho == (kIdDpSetpoint | 1U), "dpctl filters both with one mask");
static_assert(kIdDpDatum == (kIdDpEnvironment | 1U), "dpctl filters both with one mask");
inline constexpr std::uint32_t kIdHeartbeatBase = 0x700U;  ///< + CiA 301 node id
inline constexpr std::uint8_t kNodeDpfw = 0x10U;
inline constexpr std::uint8_t kNodeOperator = 0x20U;
inline constexpr std::uint8_t kNodeThrusterBase = 0x30U;  ///< + thruster index

/// Authenticated frames (issue 16, firmware/security/frame_auth.hpp): each secured data frame is
/// followed by its authenticator at identifier + kIdAuthOffset (OperatorCommandAuth 0x500, ...).
inline constexpr std::uint32_t kIdAuthOffset = 0x400U;
/// The secured streams, numbered as the units of the frame_auth_rejected alert: 0 OperatorCommand,
/// 1 AlertAcknowledge (the panel's key), 2 the thruster commands ThrusterCommand0..7 (dpfw's key;
/// one unit for the block, so that an attack on every drive is one alert), 3 a redundant pair's
/// frames: its states DpRedundancyA/B and the active one's DpDatum (dpfw's key). The first
/// identifier of unit u. O(1).
inline constexpr std::size_t kSecuredStreams = 4U;
[[nodiscard]] constexpr std::uint32_t secured_identifier(std::size_t unit) noexcept {
  return unit == 0U   ? kIdOperatorCommand
         : unit == 1U ? kIdAlertAcknowledge
         : unit == 2U ? kIdThrusterCommandBase
                      : kIdDpRedundancyBase;
}
static_assert(kIdThrusterCommandBase + kMaxThrusters <= kIdThrusterFeedbackBase,
              "the command identifiers of kMaxThrusters units overlap the feedback block");

}  // namespace dp::protocol
