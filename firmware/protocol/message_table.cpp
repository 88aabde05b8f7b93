// The message table. Keep in step with dp_can.dbc (the test fails otherwise).
#include <array>
#include <cstring>

#include "firmware/protocol/iso_address_claim.hpp"
#include "firmware/protocol/message_spec.hpp"

namespace dp::protocol {

namespace {

constexpr auto kLe = ByteOrder::kLittleEndian;
constexpr auto kNa = Reserved::kNmea2000;
constexpr auto kNo = Reserved::kNone;

// ---- sensor bus: NMEA 2000 (field layouts from canboat docs/canboat.json) ----
constexpr std::array kPositionRapid{
    SignalSpec{"Latitude", 0, 32, kLe, true, 1e-7, 0.0, -90.0, 90.0, "deg", kNa},
    SignalSpec{"Longitude", 32, 32, kLe, true, 1e-7, 0.0, -180.0, 180.0, "deg", kNa},
};
// PGN 129029 GNSS Position Data, a fast packet (fast_packet.hpp): each frame is a header byte
// (frame counter, sequence id) and 7 bytes of the packet (frame 0: the length and 6). The
// packet's fields are decoded by gnss_position_data.hpp after reassembly, not from a frame.
constexpr std::array kGnssPositionDataFrame{
    SignalSpec{"FrameCounter", 0, 5, kLe, false, 1.0, 0.0, 0.0, 31.0, "", kNo},
    SignalSpec{"SequenceId", 5, 3, kLe, false, 1.0, 0.0, 0.0, 7.0, "", kNo},
    SignalSpec{"Byte1", 8, 8, kLe, false, 1.0, 0.0, 0.0, 255.0, "", kNo},
    SignalSpec{"Byte2", 16, 8, kLe, false, 1.0, 0.0, 0.0, 255.0, "", kNo},
    SignalSpec{"Byte3", 24, 8, kLe, false, 1.0, 0.0, 0.0, 255.0, "", kNo},
    SignalSpec{"Byte4", 32, 8, kLe, false, 1.0, 0.0, 0.0, 255.0, "", kNo},
    SignalSpec{"Byte5", 40, 8, kLe, false, 1.0, 0.0, 0.0, 255.0, "", kNo},
    SignalSpec{"Byte6", 48, 8, kLe, false, 1.0, 0.0, 0.0, 255.0, "", kNo},
    SignalSpec{"Byte7", 56, 8, kLe, false, 1.0, 0.0, 0.0, 255.0, "", kNo},
};
// ISO 11783-5 network management (iso_address_claim.hpp): decoded by that file, the layout here
// documents the fields.
constexpr std::array kIsoRequest{
    SignalSpec{"RequestedPgn", 0, 24, kLe, false, 1.0, 0.0, 0.0, 262143.0, "", kNo},
};
constexpr std::array kIsoAddressClaim{
    SignalSpec{"UniqueNumber", 0, 21, kLe, false, 1.0, 0.0, 0.0, 2097151.0, "", kNo},
    SignalSpec{"ManufacturerCode", 21, 11, kLe, false, 1.0, 0.0, 0.0, 2047.0, "", kNo},
    SignalSpec{"DeviceInstanceLower", 32, 3, kLe, false, 1.0, 0.0, 0.0, 7.0, "", kNo},
    SignalSpec{"DeviceInstanceUpper", 35, 5, kLe, false, 1.0, 0.0, 0.0, 31.0, "", kNo},
    SignalSpec{"DeviceFunction", 40, 8, kLe, false, 1.0, 0.0, 0.0, 255.0, "", kNo},
    SignalSpec{"Spare", 48, 1, kLe, false, 1.0, 0.0, 0.0, 1.0, "", kNo},
    SignalSpec{"DeviceClass", 49, 7, kLe, false, 1.0, 0.0, 0.0, 127.0, "", kNo},
    SignalSpec{"SystemInstance", 56, 4, kLe, false, 1.0, 0.0, 0.0, 15.0, "", kNo},
    SignalSpec{"IndustryGroup", 60, 3, kLe, false, 1.0, 0.0, 0.0, 7.0, "", kNo},
    SignalSpec{"ArbitraryAddressCapable", 63, 1, kLe, false, 1.0, 0.0, 0.0, 1.0, "", kNo},
};
constexpr std::array kVesselHeading{
    SignalSpec{"Sid", 0, 8, kLe, false, 1.0, 0.0, 0.0, 253.0, "", kNa},
    SignalSpec{"Heading", 8, 16, kLe, false, 1e-4, 0.0, 0.0, 6.5532, "rad", kNa},
    SignalSpec{"Deviation", 24, 16, kLe, true, 1e-4, 0.0, -3.2767, 3.2765, "rad", kNa},
    SignalSpec{"Variation", 40, 16, kLe, true, 1e-4, 0.0, -3.2767, 3.2765, "rad", kNa},
    SignalSpec{"Reference", 56, 2, kLe, false, 1.0, 0.0, 0.0, 1.0, "", kNa},
};
constexpr std::array kRateOfTurn{
    SignalSpec{"Sid", 0, 8, kLe, false, 1.0, 0.0, 0.0, 253.0, "", kNa},
    SignalSpec{"Rate", 8, 32, kLe, true, 3.125e-8, 0.0, -67.1088, 67.1088, "rad/s", kNa},
};
constexpr std::array kAttitude{
    SignalSpec{"Sid", 0, 8, kLe, false, 1.0, 0.0, 0.0, 253.0, "", kNa},
    SignalSpec{"Yaw", 8, 16, kLe, true, 1e-4, 0.0, -3.2767, 3.2765, "rad", kNa},
    SignalSpec{"Pitch", 24, 16, kLe, true, 1e-4, 0.0, -3.2767, 3.2765, "rad", kNa},
    SignalSpec{"Roll", 40, 16, kLe, true, 1e-4, 0.0, -3.2767, 3.2765, "rad", kNa},
};
constexpr std::array kWindData{
    SignalSpec{"Sid", 0, 8, kLe, false, 1.0, 0.0, 0.0, 253.0, "", kNa},
    SignalSpec{"WindSpeed", 8, 16, kLe, false, 0.01, 0.0, 0.0, 655.32, "m/s", kNa},
    SignalSpec{"WindAngle", 24, 16, kLe, false, 1e-4, 0.0, 0.0, 6.5532, "rad", kNa},
    SignalSpec{"Reference", 40, 3, kLe, false, 1.0, 0.0, 0.0, 5.0, "", kNa},
};

// ---- control bus: project frames; Crc + Counter are the E2E protection ----
constexpr SignalSpec kCrc{"Crc", 0, 8, kLe, false, 1.0, 0.0, 0.0, 255.0, "", kNo};
constexpr SignalSpec kCounter{"Counter", 8, 4, kLe, false, 1.0, 0.0, 0.0, 15.0, "", kNo};

// Prepends the two E2E signals to a message's own signals.
template <std::size_t N>
constexpr std::array<SignalSpec, N + 2U> with_e2e(const std::array<SignalSpec, N>& own) noexcept {
  std::array<SignalSpec, N + 2U> out{kCrc, kCounter};
  for (std::size_t i = 0U; i < N; ++i) {
    out[i + 2U] = own[i];
  }
  return out;
}

constexpr auto kOperatorCommand = with_e2e(std::array{
    SignalSpec{"ModeRequest", 12, 4, kLe, false, 1.0, 0.0, 0.0, 15.0, "", kNo},
    SignalSpec{"SetpointNorth", 16, 16, kLe, true, 0.1, 0.0, -3276.8, 3276.7, "m", kNo},
    SignalSpec{"SetpointEast", 32, 16, kLe, true, 0.1, 0.0, -3276.8, 3276.7, "m", kNo},
    SignalSpec{"SetpointHeading", 48, 16, kLe, false, 1e-4, 0.0, 0.0, 6.2832, "rad", kNo},
});
constexpr auto kThrusterCommand = with_e2e(std::array{
    SignalSpec{"Enable", 12, 1, kLe, false, 1.0, 0.0, 0.0, 1.0, "", kNo},
    SignalSpec{"DemandRatio", 16, 16, kLe, true, 1e-4, 0.0, -1.0, 1.0, "", kNo},
    SignalSpec{"Azimuth", 32, 16, kLe, false, 1e-4, 0.0, 0.0, 6.2832, "rad", kNo},
});
constexpr auto kThrusterFeedback = with_e2e(std::array{
    SignalSpec{"Ready", 12, 1, kLe, false, 1.0, 0.0, 0.0, 1.0, "", kNo},
    SignalSpec{"Fault", 13, 1, kLe, false, 1.0, 0.0, 0.0, 1.0, "", kNo},
    SignalSpec{"ThrustRatio", 16, 16, kLe, true, 1e-4, 0.0, -1.0, 1.0, "", kNo},
    SignalSpec{"Azimuth", 32, 16, kLe, false, 1e-4, 0.0, 0.0, 6.2832, "rad", kNo},
    SignalSpec{"Speed", 48, 16, kLe, true, 0.1, 0.0, -3276.8, 3276.7, "rpm", kNo},
});
constexpr auto kDpStatus = with_e2e(std::array{
    SignalSpec{"Mode", 12, 4, kLe, false, 1.0, 0.0, 0.0, 15.0, "", kNo},
    SignalSpec{"ActiveAlarms", 16, 32, kLe, false, 1.0, 0.0, 0.0, 4294967295.0, "", kNo},
    SignalSpec{"SaturatedSurge", 48, 1, kLe, false, 1.0, 0.0, 0.0, 1.0, "", kNo},
    SignalSpec{"SaturatedSway", 49, 1, kLe, false, 1.0, 0.0, 0.0, 1.0, "", kNo},
    SignalSpec{"SaturatedYaw", 50, 1, kLe, false, 1.0, 0.0, 0.0, 1.0, "", kNo},
    SignalSpec{"ConsequenceState", 51, 2, kLe, false, 1.0, 0.0, 0.0, 3.0, "", kNo},
    SignalSpec{"AlarmUnacknowledged", 53, 1, kLe, false, 1.0, 0.0, 0.0, 1.0, "", kNo},
    SignalSpec{"WarningUnacknowledged", 54, 1, kLe, false, 1.0, 0.0, 0.0, 1.0, "", kNo},
    SignalSpec{"ActiveAlarmsHigh", 55, 8, kLe, false, 1.0, 0.0, 0.0, 255.0, "", kNo},
});
constexpr auto kAlertAcknowledge = with_e2e(std::array{
    SignalSpec{"Scope", 12, 1, kLe, false, 1.0, 0.0, 0.0, 1.0, "", kNo},
    SignalSpec{"AlertId", 16, 8, kLe, false, 1.0, 0.0, 0.0, 255.0, "", kNo},
    SignalSpec{"Unit", 24, 8, kLe, false, 1.0, 0.0, 0.0, 255.0, "", kNo},
});
constexpr auto kDpAlertEvent = with_e2e(std::array{
    SignalSpec{"State", 12, 2, kLe, false, 1.0, 0.0, 0.0, 3.0, "", kNo},
    SignalSpec{"Repeat", 14, 1, kLe, false, 1.0, 0.0, 0.0, 1.0, "", kNo},
    SignalSpec{"AlertId", 16, 8, kLe, false, 1.0, 0.0, 0.0, 255.0, "", kNo},
    SignalSpec{"Unit", 24, 8, kLe, false, 1.0, 0.0, 0.0, 255.0, "", kNo},
    SignalSpec{"Priority", 32, 2, kLe, false, 1.0, 0.0, 0.0, 3.0, "", kNo},
    SignalSpec{"Time", 40, 24, kLe, false, 0.1, 0.0, 0.0, 1677721.5, "s", kNo},
});
constexpr auto kDpEstimatePosition = with_e2e(std::array{
    SignalSpec{"EstNorth", 16, 24, kLe, true, 1e-3, 0.0, -8388.608, 8388.607, "m", kNo},
    SignalSpec{"EstEast", 40, 24, kLe, true, 1e-3, 0.0, -8388.608, 8388.607, "m", kNo},
});
constexpr auto kDpEstimateMotion = with_e2e(std::array{
    SignalSpec{"EstHeading", 16, 16, kLe, false, 1e-4, 0.0, 0.0, 6.2832, "rad", kNo},
    SignalSpec{"EstSurgeSpeed", 32, 16, kLe, true, 1e-3, 0.0, -32.768, 32.767, "m/s", kNo},
    SignalSpec{"EstSwaySpeed", 48, 16, kLe, true, 1e-3, 0.0, -32.768, 32.767, "m/s", kNo},
});
constexpr auto kDpCycleStats = with_e2e(std::array{
    SignalSpec{"CycleTimeP99", 16, 16, kLe, false, 1.0, 0.0, 0.0, 65535.0, "us", kNo},
    SignalSpec{"LatenessP99", 32, 16, kLe, false, 1.0, 0.0, 0.0, 65535.0, "us", kNo},
    SignalSpec{"Overruns", 48, 16, kLe, false, 1.0, 0.0, 0.0, 65535.0, "", kNo},
});

// The observer's bias (issue 18): the slowly varying environmental force the wind feed-forward
// does not explain (current, wave drift, model error), NED. 100 N and 1 kN m resolution: the
// paper ship's limits are 1 MN / 0.3 MN / 7.6 MN m (Table 3).
constexpr auto kDpEnvironment = with_e2e(std::array{
    SignalSpec{"Valid", 12, 1, kLe, false, 1.0, 0.0, 0.0, 1.0, "", kNo},
    SignalSpec{"BiasNorth", 16, 16, kLe, true, 100.0, 0.0, -3276800.0, 3276700.0, "N", kNo},
    SignalSpec{"BiasEast", 32, 16, kLe, true, 100.0, 0.0, -3276800.0, 3276700.0, "N", kNo},
    SignalSpec{"BiasYaw", 48, 16, kLe, true, 1000.0, 0.0, -32768000.0, 32767000.0, "N.m", kNo},
});

// The local NED origin (issue 14): 1e-5 deg (1.1 m) resolution, the grid dpfw keeps its datum
// on (firmware/estimation/geodesy.hpp), so the value on the bus is the datum, not a rounding.
constexpr auto kDpDatum = with_e2e(std::array{
    SignalSpec{"Latitude", 12, 25, kLe, true, 1e-5, 0.0, -90.0, 90.0, "deg", kNo},
    SignalSpec{"Longitude", 37, 26, kLe, true, 1e-5, 0.0, -180.0, 180.0, "deg", kNo},
    SignalSpec{"Follows", 63, 1, kLe, false, 1.0, 0.0, 0.0, 1.0, "", kNo},
});

constexpr auto kDpVersion = with_e2e(std::array{
    SignalSpec{"Dirty", 12, 1, kLe, false, 1.0, 0.0, 0.0, 1.0, "", kNo},
    SignalSpec{"CommitKnown", 13, 1, kLe, false, 1.0, 0.0, 0.0, 1.0, "", kNo},
    SignalSpec{"Major", 16, 6, kLe, false, 1.0, 0.0, 0.0, 63.0, "", kNo},
    SignalSpec{"Minor", 22, 6, kLe, false, 1.0, 0.0, 0.0, 63.0, "", kNo},
    SignalSpec{"Patch", 28, 8, kLe, false, 1.0, 0.0, 0.0, 255.0, "", kNo},
    SignalSpec{"Commit", 36, 28, kLe, false, 1.0, 0.0, 0.0, 268435455.0, "", kNo},
});

// Authenticator of a secured frame (issue 16, firmware/security/frame_auth.hpp).
constexpr std::array kAuthenticator{
    SignalSpec{"Freshness", 0, 32, kLe, false, 1.0, 0.0, 0.0, 4294967295.0, "ms", kNo},
    SignalSpec{"Mac", 32, 32, kLe, false, 1.0, 0.0, 0.0, 4294967295.0, "", kNo},
};

constexpr auto kDpSetpoint = with_e2e(std::array{
    SignalSpec{"SetpointNorth", 16, 16, kLe, true, 0.1, 0.0, -3276.8, 3276.7, "m", kNo},
    SignalSpec{"SetpointEast", 32, 16, kLe, true, 0.1, 0.0, -3276.8, 3276.7, "m", kNo},
    SignalSpec{"SetpointHeading", 48, 16, kLe, false, 1e-4, 0.0, 0.0, 6.2832, "rad", kNo},
});

// A redundant pair's controller state (issue 13): the role (0 listening, 1 standby, 2 active),
// the instance's health (0 unable, 1 degraded, 2 full), and what the active one holds (engaged,
// the operator's setpoint: positions at the OperatorCommand's resolution, the heading on a
// 2e-4 rad grid so that the health has two bits) so the standby holds the same.
constexpr auto kDpRedundancy = with_e2e(std::array{
    SignalSpec{"Role", 12, 2, kLe, false, 1.0, 0.0, 0.0, 2.0, "", kNo},
    SignalSpec{"Health", 14, 2, kLe, false, 1.0, 0.0, 0.0, 2.0, "", kNo},
    SignalSpec{"Engaged", 16, 1, kLe, false, 1.0, 0.0, 0.0, 1.0, "", kNo},
    SignalSpec{"SetpointNorth", 17, 16, kLe, true, 0.1, 0.0, -3276.8, 3276.7, "m", kNo},
    SignalSpec{"SetpointEast", 33, 16, kLe, true, 0.1, 0.0, -3276.8, 3276.7, "m", kNo},
    SignalSpec{"SetpointHeading", 49, 15, kLe, false, 2e-4, 0.0, 0.0, 6.2832, "rad", kNo},
});

constexpr auto kDpCommandEcho = with_e2e(std::array{
    SignalSpec{"Outcome", 12, 4, kLe, false, 1.0, 0.0, 0.0, 15.0, "", kNo},
    SignalSpec{"ModeRequest", 16, 4, kLe, false, 1.0, 0.0, 0.0, 15.0, "", kNo},
    SignalSpec{"Freshness", 32, 32, kLe, false, 1.0, 0.0, 0.0, 4294967295.0, "ms", kNo},
});

// CiA 301 heartbeat: one byte, the node state.
constexpr std::array kHeartbeat{
    SignalSpec{"NodeState", 0, 8, kLe, false, 1.0, 0.0, 0.0, 255.0, "", kNo},
};

constexpr std::uint32_t nmea_id(std::uint8_t priority, std::uint32_t pgn) noexcept {
  return (static_cast<std::uint32_t>(priority) << 26U) | (pgn << 8U);
}

constexpr MessageSpec sensor(const char* name, std::uint8_t prio, std::uint32_t pgn,
                             std::uint16_t cycle_ms, std::span<const SignalSpec> s) noexcept {
  return MessageSpec{name, nmea_id(prio, pgn), true, 8, Bus::kSensor, false, cycle_ms, s};
}
// A PDU1 PGN (PF < 240) sent to every device: destination 255 in the identifier's PS byte.
constexpr MessageSpec sensor_global(const char* name, std::uint8_t prio, std::uint32_t pgn,
                                    std::uint8_t dlc, std::span<const SignalSpec> s) noexcept {
  return MessageSpec{name, nmea_id(prio, pgn | 0xFFU), true, dlc, Bus::kSensor, false, 0, s};
}
constexpr MessageSpec control(const char* name, std::uint32_t id, std::span<const SignalSpec> s,
                              std::uint16_t cycle_ms = 100) noexcept {
  return MessageSpec{name, id, false, 8, Bus::kControl, true, cycle_ms, s};
}
constexpr MessageSpec authenticator(const char* name, std::uint32_t data_id,
                                    std::uint16_t cycle_ms = 100) noexcept {
  return MessageSpec{name,     data_id + kIdAuthOffset, false, 8, Bus::kControl, false,
                     cycle_ms, kAuthenticator};
}
constexpr MessageSpec heartbeat(const char* name, std::uint8_t node) noexcept {
  return MessageSpec{name,      kIdHeartbeatBase + node, false, 1, Bus::kControl, false, 1000,
                     kHeartbeat};
}

constexpr std::array kMessages{
    sensor("PositionRapidUpdate", 2, kPgnPositionRapid, 100, kPositionRapid),
    sensor("GnssPositionData", 3, kPgnGnssPositionData, 1000, kGnssPositionDataFrame),
    sensor_global("IsoRequest", 6, kPgnIsoRequest, 3, kIsoRequest),
    sensor_global("IsoAddressClaim", 6, kPgnIsoAddressClaim, 8, kIsoAddressClaim),
    sensor("VesselHeading", 2, kPgnVesselHeading, 100, kVesselHeading),
    sensor("RateOfTurn", 2, kPgnRateOfTurn, 100, kRateOfTurn),
    sensor("Attitude", 3, kPgnAttitude, 1000, kAttitude),
    sensor("WindData", 2, kPgnWindData, 100, kWindData),
    control("OperatorCommand", kIdOperatorCommand, kOperatorCommand),
    control("AlertAcknowledge", kIdAlertAcknowledge, kAlertAcknowledge, 0),
    control("ThrusterCommand0", kIdThrusterCommandBase + 0U, kThrusterCommand),
    control("ThrusterCommand1", kIdThrusterCommandBase + 1U, kThrusterCommand),
    control("ThrusterCommand2", kIdThrusterCommandBase + 2U, kThrusterCommand),
    control("ThrusterCommand3", kIdThrusterCommandBase + 3U, kThrusterCommand),
    control("ThrusterCommand4", kIdThrusterCommandBase + 4U, kThrusterCommand),
    control("ThrusterCommand5", kIdThrusterCommandBase + 5U, kThrusterCommand),
    control("ThrusterCommand6", kIdThrusterCommandBase + 6U, kThrusterCommand),
    control("ThrusterCommand7", kIdThrusterCommandBase + 7U, kThrusterCommand),
    control("ThrusterFeedback0", kIdThrusterFeedbackBase + 0U, kThrusterFeedback),
    control("ThrusterFeedback1", kIdThrusterFeedbackBase + 1U, kThrusterFeedback),
    control("ThrusterFeedback2", kIdThrusterFeedbackBase + 2U, kThrusterFeedback),
    control("ThrusterFeedback3", kIdThrusterFeedbackBase + 3U, kThrusterFeedback),
    control("ThrusterFeedback4", kIdThrusterFeedbackBase + 4U, kThrusterFeedback),
    control("ThrusterFeedback5", kIdThrusterFeedbackBase + 5U, kThrusterFeedback),
    control("ThrusterFeedback6", kIdThrusterFeedbackBase + 6U, kThrusterFeedback),
    control("ThrusterFeedback7", kIdThrusterFeedbackBase + 7U, kThrusterFeedback),
    control("DpStatus", kIdDpStatus, kDpStatus),
    control("DpEstimatePosition", kIdDpEstimatePosition, kDpEstimatePosition),
    control("DpEstimateMotion", kIdDpEstimateMotion, kDpEstimateMotion),
    control("DpCycleStats", kIdDpCycleStats, kDpCycleStats),
    control("DpAlertEvent", kIdDpAlertEvent, kDpAlertEvent),
    control("DpVersion", kIdDpVersion, kDpVersion, 1000),
    control("DpSetpoint", kIdDpSetpoint, kDpSetpoint),
    control("DpCommandEcho", kIdDpCommandEcho, kDpCommandEcho, 0),
    control("DpEnvironment", kIdDpEnvironment, kDpEnvironment, 1000),
    control("DpDatum", kIdDpDatum, kDpDatum, 1000),
    control("DpRedundancyA", kIdDpRedundancyBase + 0U, kDpRedundancy),
    control("DpRedundancyB", kIdDpRedundancyBase + 1U, kDpRedundancy),
    authenticator("OperatorCommandAuth", kIdOperatorCommand),
    authenticator("AlertAcknowledgeAuth", kIdAlertAcknowledge, 0),
    authenticator("ThrusterCommandAuth0", kIdThrusterCommandBase + 0U),
    authenticator("ThrusterCommandAuth1", kIdThrusterCommandBase + 1U),
    authenticator("ThrusterCommandAuth2", kIdThrusterCommandBase + 2U),
    authenticator("ThrusterCommandAuth3", kIdThrusterCommandBase + 3U),
    authenticator("ThrusterCommandAuth4", kIdThrusterCommandBase + 4U),
    authenticator("ThrusterCommandAuth5", kIdThrusterCommandBase + 5U),
    authenticator("ThrusterCommandAuth6", kIdThrusterCommandBase + 6U),
    authenticator("ThrusterCommandAuth7", kIdThrusterCommandBase + 7U),
    authenticator("DpDatumAuth", kIdDpDatum, 1000),
    authenticator("DpRedundancyAuthA", kIdDpRedundancyBase + 0U),
    authenticator("DpRedundancyAuthB", kIdDpRedundancyBase + 1U),
    heartbeat("HeartbeatDpfw", kNodeDpfw),
    heartbeat("HeartbeatOperator", kNodeOperator),
    heartbeat("HeartbeatThruster0", kNodeThrusterBase + 0U),
    heartbeat("HeartbeatThruster1", kNodeThrusterBase + 1U),
    heartbeat("HeartbeatThruster2", kNodeThrusterBase + 2U),
    heartbeat("HeartbeatThruster3", kNodeThrusterBase + 3U),
    heartbeat("HeartbeatThruster4", kNodeThrusterBase + 4U),
    heartbeat("HeartbeatThruster5", kNodeThrusterBase + 5U),
    heartbeat("HeartbeatThruster6", kNodeThrusterBase + 6U),
    heartbeat("HeartbeatThruster7", kNodeThrusterBase + 7U),
};

}  // namespace

const SignalSpec* MessageSpec::signal(const char* signal_name) const noexcept {
  for (const SignalSpec& s : signals) {
    if (std::strcmp(s.name, signal_name) == 0) {
      return &s;
    }
  }
  return nullptr;
}

std::span<const MessageSpec> all_messages() noexcept {
  return kMessages;
}

const MessageSpec* find_message(const char* name) noexcept {
  for (const MessageSpec& m : kMessages) {
    if (std::strcmp(m.name, name) == 0) {
      return &m;
    }
  }
  return nullptr;
}

Nmea2000Id parse_nmea2000_id(std::uint32_t id29) noexcept {
  Nmea2000Id out{};
  out.priority = static_cast<std::uint8_t>((id29 >> 26U) & 0x7U);
  out.source = static_cast<std::uint8_t>(id29 & 0xFFU);
  const std::uint32_t dp = (id29 >> 24U) & 0x1U;
  const std::uint32_t pf = (id29 >> 16U) & 0xFFU;
  const std::uint32_t ps = (id29 >> 8U) & 0xFFU;
  if (pf >= 240U) {
    out.pgn = (dp << 16U) | (pf << 8U) | ps;
    out.destination = 0xFFU;
  } else {
    out.pgn = (dp << 16U) | (pf << 8U);
    out.destination = static_cast<std::uint8_t>(ps);
  }
  return out;
}

std::uint32_t make_nmea2000_id(std::uint8_t priority, std::uint32_t pgn,
                               std::uint8_t source) noexcept {
  return (static_cast<std::uint32_t>(priority & 0x7U) << 26U) | ((pgn & 0x1FFFFU) << 8U) | source;
}

const MessageSpec* match_frame(std::uint32_t id, bool extended) noexcept {
  if (extended) {
    const Nmea2000Id n = parse_nmea2000_id(id);
    for (const MessageSpec& m : kMessages) {
      if (m.extended && parse_nmea2000_id(m.id).pgn == n.pgn) {
        return &m;
      }
    }
    return nullptr;
  }
  for (const MessageSpec& m : kMessages) {
    if (!m.extended && m.id == id) {
      return &m;
    }
  }
  return nullptr;
}

}  // namespace dp::protocol
