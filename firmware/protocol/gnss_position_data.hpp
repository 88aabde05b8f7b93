// NMEA 2000 PGN 129029 GNSS Position Data (issue 14): the fix's quality as the receiver states
// it (method, satellites, HDOP, PDOP, integrity), which the 8-byte Position Rapid Update
// (129025) lacks. A fast packet (fast_packet.hpp) of 43 bytes plus 4 per reference station.
// Byte layout (little endian; canboat's pgns.json, which names the fields as the standard does):
//   0 SID | 1-2 date, days since 1970-01-01 | 3-6 time of day, 1e-4 s | 7-14 latitude, int64,
//   1e-16 deg | 15-22 longitude, int64, 1e-16 deg | 23-30 altitude, int64, 1e-6 m | 31 GNSS
//   type (bits 0-3), method (bits 4-7) | 32 integrity (bits 0-1) | 33 satellites | 34-35 HDOP,
//   int16, 0.01 | 36-37 PDOP, int16, 0.01 | 38-41 geoidal separation, int32, 0.01 m | 42
//   reference stations | then per station: type (bits 0-3) and id (bits 4-15), age uint16 0.01 s.
// "Not available" is the field's largest positive value (0x7F.. signed, 0xFF.. unsigned).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/protocol/fast_packet.hpp"
#include "firmware/protocol/message_spec.hpp"
#include "hal/base/status.hpp"

namespace dp::protocol {

/// Bytes before the reference-station list.
inline constexpr std::size_t kGnssPositionDataFixedBytes = 43U;

/// The fix method (byte 31, bits 4-7): the receiver's own statement of what kind of fix it is.
enum class GnssMethod : std::uint8_t {
  kNoFix = 0,
  kGnssFix = 1,  ///< autonomous
  kDgnss = 2,
  kPreciseGnss = 3,
  kRtkFixed = 4,  ///< RTK, integer ambiguities fixed: centimetres
  kRtkFloat = 5,
  kDeadReckoning = 6,  ///< "estimated": the receiver is extrapolating, no satellites used
  kManualInput = 7,
  kSimulator = 8,
  kError = 14,
  kNotAvailable = 15,
};

/// "no_fix", "gnss_fix", "dgnss", "precise_gnss", "rtk_fixed", "rtk_float", "dead_reckoning",
/// "manual", "simulator", "error", "not_available", "reserved". O(1).
[[nodiscard]] const char* to_string(GnssMethod m) noexcept;
/// The method named `name` (as to_string gives it; "reserved" names none). false if unknown.
/// O(16).
[[nodiscard]] bool gnss_method_from_string(const char* name, GnssMethod& out) noexcept;
/// The names gnss_method_from_string takes, for refusal messages.
inline constexpr const char* kGnssMethodNames =
    "no_fix, gnss_fix, dgnss, precise_gnss, rtk_fixed, rtk_float, dead_reckoning, manual, "
    "simulator, error, not_available";

struct GnssPositionData {
  std::uint8_t sid{0U};
  bool position_valid{false};  ///< latitude and longitude available
  double latitude_deg{0.0};
  double longitude_deg{0.0};
  std::uint8_t gnss_type{0U};  ///< 0 GPS, 1 GLONASS, 2 GPS+GLONASS, 3 GPS+SBAS, ...
  GnssMethod method{GnssMethod::kNotAvailable};
  std::uint8_t integrity{0U};  ///< 0 none, 1 safe, 2 caution, 3 unsafe
  bool satellites_valid{false};
  std::uint8_t satellites{0U};
  bool hdop_valid{false};
  double hdop{0.0};
  bool pdop_valid{false};
  double pdop{0.0};
  std::uint8_t reference_stations{0U};
  /// When the fix was taken (the receiver's GNSS time, UTC), if stated.
  bool time_valid{false};
  std::uint16_t days_since_1970{0U};
  double seconds_of_day{0.0};  ///< 0 <= s < 86400, 1e-4 s resolution
};

/// When the fix was taken, for the encoder (the decoder returns it in GnssPositionData).
struct GnssFixTime {
  std::uint16_t days_since_1970{0U};
  double seconds_of_day{0.0};  ///< 0 <= s < 86400, at 1e-4 s
};

/// Encodes PGN 129029's 43 bytes (no reference stations): the fields of `in` that are valid,
/// "not available" for the rest and for altitude and geoidal separation (not carried by
/// GnssPositionData), reserved bits 1. The layout the decoder reads, so a sender (the plant)
/// and the firmware share it. kInvalidArgument for a time of day outside 0..86400 s or a
/// position outside +-90 / +-180 deg. O(1).
[[nodiscard]] Status encode_gnss_position_data(
    const GnssPositionData& in, const GnssFixTime& time,
    std::array<std::uint8_t, kGnssPositionDataFixedBytes>& out) noexcept;

/// Decodes a reassembled PGN 129029. kInvalidArgument if the packet is another PGN, shorter
/// than 43 bytes, or shorter than its reference-station list says; kOk otherwise (fields the
/// sender marks not available are flagged, never read as numbers). O(1).
[[nodiscard]] Status decode_gnss_position_data(const FastPacket& packet,
                                               GnssPositionData& out) noexcept;

}  // namespace dp::protocol
