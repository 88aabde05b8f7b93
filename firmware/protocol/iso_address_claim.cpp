#include "firmware/protocol/iso_address_claim.hpp"

#include "firmware/common/hex.hpp"

namespace dp::protocol {

namespace {

constexpr std::uint64_t bits(std::uint64_t v, unsigned width) noexcept {
  return v & ((std::uint64_t{1U} << width) - 1U);
}

}  // namespace

IsoName pack_iso_name(const IsoNameFields& f) noexcept {
  return bits(f.unique_number, 21U) | (bits(f.manufacturer_code, 11U) << 21U) |
         (bits(f.device_instance_lower, 3U) << 32U) | (bits(f.device_instance_upper, 5U) << 35U) |
         (bits(f.device_function, 8U) << 40U) | (bits(f.device_class, 7U) << 49U) |
         (bits(f.system_instance, 4U) << 56U) | (bits(f.industry_group, 3U) << 60U) |
         (static_cast<std::uint64_t>(f.arbitrary_address_capable ? 1U : 0U) << 63U);
}

IsoNameFields unpack_iso_name(IsoName n) noexcept {
  IsoNameFields f{};
  f.unique_number = static_cast<std::uint32_t>(bits(n, 21U));
  f.manufacturer_code = static_cast<std::uint16_t>(bits(n >> 21U, 11U));
  f.device_instance_lower = static_cast<std::uint8_t>(bits(n >> 32U, 3U));
  f.device_instance_upper = static_cast<std::uint8_t>(bits(n >> 35U, 5U));
  f.device_function = static_cast<std::uint8_t>(bits(n >> 40U, 8U));
  f.device_class = static_cast<std::uint8_t>(bits(n >> 49U, 7U));
  f.system_instance = static_cast<std::uint8_t>(bits(n >> 56U, 4U));
  f.industry_group = static_cast<std::uint8_t>(bits(n >> 60U, 3U));
  f.arbitrary_address_capable = (n >> 63U) != 0U;
  return f;
}

bool parse_iso_name(const char* text, IsoName& out) noexcept {
  if (text == nullptr || text[0] != '0' || (text[1] != 'x' && text[1] != 'X')) {
    return false;
  }
  IsoName v = 0U;
  for (std::size_t i = 0U; i < 16U; ++i) {
    const int d = dp::hex_digit(text[2U + i]);
    if (d < 0) {
      return false;  // also a string shorter than 16 digits: its NUL is no digit
    }
    v = (v << 4U) | static_cast<std::uint64_t>(d);
  }
  if (text[18] != '\0') {
    return false;
  }
  out = v;
  return true;
}

void format_iso_name(IsoName name, std::array<char, kIsoNameTextSize>& out) noexcept {
  constexpr const char* kHex = "0123456789ABCDEF";
  out[0] = '0';
  out[1] = 'x';
  for (std::size_t i = 0U; i < 16U; ++i) {
    out[2U + i] = kHex[(name >> (4U * (15U - i))) & 0xFU];
  }
  out[18] = '\0';
}

Status decode_address_claim(const hal::CanFrame& frame, AddressClaim& out) noexcept {
  if (!frame.extended || frame.dlc != 8U ||
      parse_nmea2000_id(frame.id).pgn != kPgnIsoAddressClaim) {
    return Status::kInvalidArgument;
  }
  IsoName n = 0U;
  for (std::size_t b = 0U; b < 8U; ++b) {
    n |= static_cast<std::uint64_t>(frame.data[b]) << (8U * b);
  }
  out.source = parse_nmea2000_id(frame.id).source;
  out.name = n;
  return Status::kOk;
}

Status encode_address_claim(IsoName name, std::uint8_t source, hal::CanFrame& out) noexcept {
  out = hal::CanFrame{};
  out.id = make_nmea2000_id(kIsoNetworkPriority, kPgnIsoAddressClaim | kGlobalAddress, source);
  out.extended = true;
  out.dlc = 8U;
  for (std::size_t b = 0U; b < 8U; ++b) {
    out.data[b] = static_cast<std::uint8_t>(name >> (8U * b));
  }
  return Status::kOk;
}

Status decode_iso_request(const hal::CanFrame& frame, IsoRequest& out) noexcept {
  if (!frame.extended || frame.dlc < 3U) {
    return Status::kInvalidArgument;
  }
  const Nmea2000Id id = parse_nmea2000_id(frame.id);
  if (id.pgn != kPgnIsoRequest) {
    return Status::kInvalidArgument;
  }
  out.source = id.source;
  out.destination = id.destination;
  out.pgn = static_cast<std::uint32_t>(frame.data[0]) |
            (static_cast<std::uint32_t>(frame.data[1]) << 8U) |
            (static_cast<std::uint32_t>(frame.data[2]) << 16U);
  return Status::kOk;
}

Status encode_iso_request(std::uint32_t pgn, std::uint8_t source, std::uint8_t destination,
                          hal::CanFrame& out) noexcept {
  if (pgn > 0x3FFFFU) {
    return Status::kInvalidArgument;
  }
  out = hal::CanFrame{};
  // PDU1: the PS byte of the identifier is the destination.
  out.id = make_nmea2000_id(kIsoNetworkPriority, kPgnIsoRequest | destination, source);
  out.extended = true;
  out.dlc = 3U;
  out.data[0] = static_cast<std::uint8_t>(pgn);
  out.data[1] = static_cast<std::uint8_t>(pgn >> 8U);
  out.data[2] = static_cast<std::uint8_t>(pgn >> 16U);
  return Status::kOk;
}

}  // namespace dp::protocol
