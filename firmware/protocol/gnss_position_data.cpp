#include "firmware/protocol/gnss_position_data.hpp"

#include <cmath>
#include <cstring>
#include <limits>

namespace dp::protocol {

namespace {

std::uint64_t le(const FastPacket& p, std::size_t at, std::size_t bytes) noexcept {
  std::uint64_t v = 0U;
  for (std::size_t i = 0U; i < bytes; ++i) {
    v |= std::uint64_t{p.data[at + i]} << (8U * i);
  }
  return v;
}

// The two's-complement value of an n-byte field. O(1).
std::int64_t signed_le(const FastPacket& p, std::size_t at, std::size_t bytes) noexcept {
  const std::uint64_t u = le(p, at, bytes);
  if (bytes == 8U) {
    return static_cast<std::int64_t>(u);
  }
  const std::uint64_t sign = std::uint64_t{1U} << (8U * bytes - 1U);
  return static_cast<std::int64_t>(u ^ sign) - static_cast<std::int64_t>(sign);
}

}  // namespace

const char* to_string(GnssMethod m) noexcept {
  switch (m) {
    case GnssMethod::kNoFix:
      return "no_fix";
    case GnssMethod::kGnssFix:
      return "gnss_fix";
    case GnssMethod::kDgnss:
      return "dgnss";
    case GnssMethod::kPreciseGnss:
      return "precise_gnss";
    case GnssMethod::kRtkFixed:
      return "rtk_fixed";
    case GnssMethod::kRtkFloat:
      return "rtk_float";
    case GnssMethod::kDeadReckoning:
      return "dead_reckoning";
    case GnssMethod::kManualInput:
      return "manual";
    case GnssMethod::kSimulator:
      return "simulator";
    case GnssMethod::kError:
      return "error";
    case GnssMethod::kNotAvailable:
      return "not_available";
  }
  return "reserved";
}

bool gnss_method_from_string(const char* name, GnssMethod& out) noexcept {
  for (std::uint8_t code = 0U; code < 16U && name != nullptr; ++code) {
    const auto m = static_cast<GnssMethod>(code);
    const char* known = to_string(m);
    if (std::strcmp(known, "reserved") != 0 && std::strcmp(known, name) == 0) {
      out = m;
      return true;
    }
  }
  return false;
}

Status encode_gnss_position_data(
    const GnssPositionData& in, const GnssFixTime& time,
    std::array<std::uint8_t, kGnssPositionDataFixedBytes>& out) noexcept {
  if (!(time.seconds_of_day >= 0.0 && time.seconds_of_day < 86400.0) ||
      (in.position_valid &&
       !(std::fabs(in.latitude_deg) <= 90.0 && std::fabs(in.longitude_deg) <= 180.0))) {
    return Status::kInvalidArgument;
  }
  std::array<std::uint8_t, kGnssPositionDataFixedBytes> d{};
  d.fill(0xFFU);  // not available, reserved bits 1
  auto put = [&d](std::size_t at, std::size_t bytes, std::uint64_t v) noexcept {
    for (std::size_t b = 0U; b < bytes; ++b) {
      d[at + b] = static_cast<std::uint8_t>(v >> (8U * b));
    }
  };
  constexpr std::uint64_t kNa64 = 0x7FFF'FFFF'FFFF'FFFFULL;
  d[0] = in.sid;
  put(1U, 2U, time.days_since_1970);
  put(3U, 4U, static_cast<std::uint64_t>(std::llround(time.seconds_of_day * 1e4)));
  put(7U, 8U,
      in.position_valid ? static_cast<std::uint64_t>(std::llround(in.latitude_deg * 1e16)) : kNa64);
  put(15U, 8U,
      in.position_valid ? static_cast<std::uint64_t>(std::llround(in.longitude_deg * 1e16))
                        : kNa64);
  put(23U, 8U, kNa64);  // altitude
  d[31] =
      static_cast<std::uint8_t>((in.gnss_type & 0x0FU) | (static_cast<unsigned>(in.method) << 4U));
  d[32] = static_cast<std::uint8_t>(0xFCU | (in.integrity & 0x03U));
  d[33] = in.satellites_valid ? in.satellites : 0xFFU;
  put(34U, 2U,
      in.hdop_valid ? static_cast<std::uint64_t>(std::llround(in.hdop * 100.0)) & 0xFFFFU
                    : 0x7FFFU);
  put(36U, 2U,
      in.pdop_valid ? static_cast<std::uint64_t>(std::llround(in.pdop * 100.0)) & 0xFFFFU
                    : 0x7FFFU);
  put(38U, 4U, 0x7FFF'FFFFU);  // geoidal separation
  d[42] = 0U;                  // no reference stations
  out = d;
  return Status::kOk;
}

Status decode_gnss_position_data(const FastPacket& packet, GnssPositionData& out) noexcept {
  if (packet.pgn != kPgnGnssPositionData || packet.length < kGnssPositionDataFixedBytes ||
      packet.length > packet.data.size()) {
    return Status::kInvalidArgument;
  }
  const std::uint8_t stations = packet.data[42];
  if (stations != 0xFFU &&
      packet.length < kGnssPositionDataFixedBytes + 4U * static_cast<std::size_t>(stations)) {
    return Status::kInvalidArgument;
  }
  GnssPositionData d{};
  d.sid = packet.data[0];
  constexpr std::int64_t kNa64 = std::numeric_limits<std::int64_t>::max();
  const std::int64_t lat = signed_le(packet, 7U, 8U);
  const std::int64_t lon = signed_le(packet, 15U, 8U);
  d.position_valid = lat != kNa64 && lon != kNa64;
  if (d.position_valid) {
    d.latitude_deg = static_cast<double>(lat) * 1e-16;
    d.longitude_deg = static_cast<double>(lon) * 1e-16;
    d.position_valid = d.latitude_deg >= -90.0 && d.latitude_deg <= 90.0 &&
                       d.longitude_deg >= -180.0 && d.longitude_deg <= 180.0;
  }
  d.gnss_type = static_cast<std::uint8_t>(packet.data[31] & 0x0FU);
  d.method = static_cast<GnssMethod>(packet.data[31] >> 4U);
  d.integrity = static_cast<std::uint8_t>(packet.data[32] & 0x03U);
  d.satellites = packet.data[33];
  d.satellites_valid = d.satellites != 0xFFU;
  const std::int64_t hdop = signed_le(packet, 34U, 2U);
  const std::int64_t pdop = signed_le(packet, 36U, 2U);
  d.hdop_valid = hdop != 0x7FFF;
  d.hdop = d.hdop_valid ? static_cast<double>(hdop) * 0.01 : 0.0;
  d.pdop_valid = pdop != 0x7FFF;
  d.pdop = d.pdop_valid ? static_cast<double>(pdop) * 0.01 : 0.0;
  d.reference_stations = stations == 0xFFU ? 0U : stations;
  const std::int64_t days =
      static_cast<std::int64_t>(packet.data[1]) | (static_cast<std::int64_t>(packet.data[2]) << 8);
  std::int64_t tod = 0;
  for (std::size_t b = 0U; b < 4U; ++b) {
    tod |= static_cast<std::int64_t>(packet.data[3U + b]) << (8U * b);
  }
  // 0xFFFF / 0xFFFFFFFF: not available; beyond 86400 s (0xFFFFFFFE and below): out of range.
  d.time_valid = days != 0xFFFF && tod < 864'000'000;
  d.days_since_1970 = d.time_valid ? static_cast<std::uint16_t>(days) : 0U;
  d.seconds_of_day = d.time_valid ? static_cast<double>(tod) * 1e-4 : 0.0;
  out = d;
  return Status::kOk;
}

}  // namespace dp::protocol
