// ISO 11783-5 network management on the NMEA 2000 sensor bus (issue 14): the address claim
// (PGN 60928) by which a device announces the 64-bit NAME it holds its source address with, and
// the ISO request (PGN 59904) that asks every device to claim again. A device may change its
// address (a conflict it lost, a new device on the bus); the NAME stays, so the firmware binds a
// sensor role to the NAME, not to the address (app/address_book.hpp).
//
// NAME (8 bytes, little endian; the fields as ISO 11783-5 and canboat's pgns.json name them):
//   bits 0-20 unique number | 21-31 manufacturer code | 32-34 device instance lower (ECU
//   instance) | 35-39 device instance upper (function instance) | 40-47 device function | 48
//   spare | 49-55 device class | 56-59 system instance | 60-62 industry group (4: marine) | 63
//   arbitrary address capable.
// Arbitration: when two devices claim one address, the numerically lower NAME keeps it; the
// other claims another address (arbitrary address capable) or announces that it cannot (a
// claim from the null address 254).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/protocol/message_spec.hpp"
#include "hal/base/status.hpp"
#include "hal/can/can_frame.hpp"

namespace dp::protocol {

inline constexpr std::uint32_t kPgnIsoRequest = 59904U;       ///< PDU1, 3 bytes: the PGN asked for
inline constexpr std::uint32_t kPgnIsoAddressClaim = 60928U;  ///< PDU1, 8 bytes: the NAME
inline constexpr std::uint8_t kNullAddress = 254U;    ///< "no address": a device that cannot claim
inline constexpr std::uint8_t kGlobalAddress = 255U;  ///< destination: every device
inline constexpr std::uint8_t kIsoNetworkPriority = 6U;  ///< both PGNs' default priority

/// The 64-bit NAME; 0 is no device's (the firmware uses it for "not bound by NAME").
using IsoName = std::uint64_t;

struct IsoNameFields {
  std::uint32_t unique_number{0U};         ///< 21 bits: the maker's serial number
  std::uint16_t manufacturer_code{0U};     ///< 11 bits: NMEA registration list (2046: experimental)
  std::uint8_t device_instance_lower{0U};  ///< 3 bits
  std::uint8_t device_instance_upper{0U};  ///< 5 bits
  std::uint8_t device_function{0U};        ///< NMEA 2000 class & function codes
  std::uint8_t device_class{0U};           ///< 7 bits
  std::uint8_t system_instance{0U};        ///< 4 bits
  std::uint8_t industry_group{0U};         ///< 3 bits; 4 marine
  bool arbitrary_address_capable{false};
};

/// The NAME of these fields; a field wider than its bits is cut to them. O(1).
[[nodiscard]] IsoName pack_iso_name(const IsoNameFields& f) noexcept;
/// The fields of a NAME. O(1).
[[nodiscard]] IsoNameFields unpack_iso_name(IsoName name) noexcept;

/// Parses "0x" followed by exactly 16 hex digits (how device lists print a NAME; case free).
/// false for anything else. O(1).
[[nodiscard]] bool parse_iso_name(const char* text, IsoName& out) noexcept;
/// "0x" + 16 upper-case hex digits + NUL.
inline constexpr std::size_t kIsoNameTextSize = 19U;
/// Writes the NAME as parse_iso_name reads it. O(1).
void format_iso_name(IsoName name, std::array<char, kIsoNameTextSize>& out) noexcept;

struct AddressClaim {
  std::uint8_t source{0U};  ///< the address claimed; kNullAddress: "cannot claim"
  IsoName name{0U};
};

/// A received frame as an address claim: extended, PGN 60928, DLC 8. kInvalidArgument
/// otherwise. O(1).
[[nodiscard]] Status decode_address_claim(const hal::CanFrame& frame, AddressClaim& out) noexcept;
/// The claim of `name` at `source`, to every device (priority 6). O(1).
[[nodiscard]] Status encode_address_claim(IsoName name, std::uint8_t source,
                                          hal::CanFrame& out) noexcept;

struct IsoRequest {
  std::uint8_t source{0U};
  std::uint8_t destination{kGlobalAddress};
  std::uint32_t pgn{0U};  ///< the PGN asked for
};
/// A received frame as an ISO request: extended, PGN 59904, DLC 3 or more (the standard sends
/// 3; some devices pad to 8). kInvalidArgument otherwise. O(1).
[[nodiscard]] Status decode_iso_request(const hal::CanFrame& frame, IsoRequest& out) noexcept;
/// A request for `pgn` from `source` (kNullAddress before a node has claimed one) to
/// `destination`. kInvalidArgument for a PGN above 18 bits. O(1).
[[nodiscard]] Status encode_iso_request(std::uint32_t pgn, std::uint8_t source,
                                        std::uint8_t destination, hal::CanFrame& out) noexcept;

}  // namespace dp::protocol
