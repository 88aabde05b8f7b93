#include "firmware/protocol/signal_codec.hpp"

#include <cmath>
#include <limits>

namespace dp::protocol {

namespace {

std::uint64_t mask_of(std::uint8_t length) noexcept {
  return length >= 64U ? ~std::uint64_t{0} : ((std::uint64_t{1} << length) - 1U);
}

std::uint64_t payload_le(const Payload& data) noexcept {
  std::uint64_t v = 0U;
  for (std::size_t i = 0U; i < data.size(); ++i) {
    v |= static_cast<std::uint64_t>(data[i]) << (8U * i);
  }
  return v;
}

void store_le(std::uint64_t v, Payload& data) noexcept {
  for (std::size_t i = 0U; i < data.size(); ++i) {
    data[i] = static_cast<std::uint8_t>(v >> (8U * i));
  }
}

// DBC Motorola numbering: the start bit is the MSB; moving towards the LSB goes down within a
// byte (bit 7 -> 0) and then to bit 7 of the next byte.
std::uint8_t next_motorola_bit(std::uint8_t bit) noexcept {
  return (bit % 8U == 0U) ? static_cast<std::uint8_t>(bit + 15U)
                          : static_cast<std::uint8_t>(bit - 1U);
}

// Highest raw values: unsigned all-ones, signed the largest positive value.
std::uint64_t max_data_raw(const SignalSpec& s) noexcept {
  return s.is_signed ? (mask_of(s.length) >> 1U) : mask_of(s.length);
}

}  // namespace

bool spec_is_valid(const SignalSpec& s) noexcept {
  if (s.length == 0U || s.length > 64U || !std::isfinite(s.factor) || s.factor == 0.0 ||
      !std::isfinite(s.offset)) {
    return false;
  }
  if (s.byte_order == ByteOrder::kLittleEndian) {
    return static_cast<unsigned>(s.start_bit) + s.length <= 64U;
  }
  std::uint8_t bit = s.start_bit;
  for (std::uint8_t i = 1U; i < s.length; ++i) {
    bit = next_motorola_bit(bit);
    if (bit >= 64U) {
      return false;
    }
  }
  return s.start_bit < 64U;
}

std::uint64_t extract_raw(const SignalSpec& s, const Payload& data) noexcept {
  if (s.byte_order == ByteOrder::kLittleEndian) {
    return (payload_le(data) >> s.start_bit) & mask_of(s.length);
  }
  std::uint64_t v = 0U;
  std::uint8_t bit = s.start_bit;
  for (std::uint8_t i = 0U; i < s.length; ++i) {
    const std::uint64_t b = (static_cast<unsigned>(data[bit / 8U]) >> (bit % 8U)) & 1U;
    v = (v << 1U) | b;
    bit = next_motorola_bit(bit);
  }
  return v;
}

void insert_raw(const SignalSpec& s, std::uint64_t raw, Payload& data) noexcept {
  raw &= mask_of(s.length);
  if (s.byte_order == ByteOrder::kLittleEndian) {
    const std::uint64_t m = mask_of(s.length) << s.start_bit;
    store_le((payload_le(data) & ~m) | (raw << s.start_bit), data);
    return;
  }
  std::uint8_t bit = s.start_bit;
  for (std::uint8_t i = 0U; i < s.length; ++i) {
    const auto shift = static_cast<std::uint8_t>(s.length - 1U - i);
    const auto b = static_cast<std::uint8_t>((raw >> shift) & 1U);
    const auto bit_mask = static_cast<std::uint8_t>(1U << (bit % 8U));
    data[bit / 8U] = static_cast<std::uint8_t>(b != 0U ? (data[bit / 8U] | bit_mask)
                                                       : (data[bit / 8U] & ~bit_mask));
    bit = next_motorola_bit(bit);
  }
}

std::int64_t extract_signed(const SignalSpec& s, const Payload& data) noexcept {
  const std::uint64_t raw = extract_raw(s, data);
  if (!s.is_signed || s.length >= 64U) {
    return static_cast<std::int64_t>(raw);
  }
  const std::uint64_t sign = std::uint64_t{1} << (s.length - 1U);
  return static_cast<std::int64_t>((raw ^ sign)) - static_cast<std::int64_t>(sign);
}

DecodedSignal decode(const SignalSpec& s, const Payload& data) noexcept {
  const std::int64_t raw = extract_signed(s, data);
  if (s.reserved == Reserved::kNmea2000) {
    const auto top = static_cast<std::int64_t>(max_data_raw(s));
    if (raw == top) {
      return {0.0, SignalState::kNotAvailable};
    }
    if (raw == top - 1) {
      return {0.0, SignalState::kError};
    }
  }
  return {static_cast<double>(raw) * s.factor + s.offset, SignalState::kValid};
}

Status encode(const SignalSpec& s, double value, Payload& data) noexcept {
  if (!std::isfinite(value)) {
    return Status::kNotFinite;
  }
  if (value < s.minimum || value > s.maximum) {
    return Status::kInvalidArgument;
  }
  const double raw_d = std::nearbyint((value - s.offset) / s.factor);
  // Data range of the raw field, excluding the reserved codes.
  const std::uint64_t top = max_data_raw(s) - (s.reserved == Reserved::kNmea2000 ? 2U : 0U);
  const double hi = static_cast<double>(top);
  const double lo = s.is_signed ? -static_cast<double>(max_data_raw(s)) - 1.0 : 0.0;
  if (raw_d < lo || raw_d > hi) {
    return Status::kInvalidArgument;
  }
  insert_raw(s, static_cast<std::uint64_t>(static_cast<std::int64_t>(raw_d)), data);
  return Status::kOk;
}

Status encode_not_available(const SignalSpec& s, Payload& data) noexcept {
  if (s.reserved != Reserved::kNmea2000) {
    return Status::kInvalidArgument;
  }
  insert_raw(s, max_data_raw(s), data);
  return Status::kOk;
}

Status encode_error(const SignalSpec& s, Payload& data) noexcept {
  if (s.reserved != Reserved::kNmea2000) {
    return Status::kInvalidArgument;
  }
  insert_raw(s, max_data_raw(s) - 1U, data);
  return Status::kOk;
}

}  // namespace dp::protocol
