// SignalSpec: one signal of a CAN frame, described as a DBC file describes it (start bit,
// length, byte order, sign, factor, offset, range, unit), so the codec table can be checked
// against the committed DBC signal for signal (tests/unit/protocol/dbc_match_test.cpp).
#pragma once

#include <cstdint>

namespace dp::protocol {

enum class ByteOrder : std::uint8_t {
  kLittleEndian,  ///< DBC "@1" (Intel): start bit is the least significant bit.
  kBigEndian,     ///< DBC "@0" (Motorola): start bit is the most significant bit.
};

/// How "not available" and "error" are coded (NMEA 2000: the largest raw value means "not
/// available", the next one down "error"; for signed fields the largest positive values).
enum class Reserved : std::uint8_t {
  kNone,      ///< Every raw value is data.
  kNmea2000,  ///< max = not available, max - 1 = error.
};

struct SignalSpec {
  const char* name;
  std::uint8_t start_bit;
  std::uint8_t length;  ///< 1..64 bits.
  ByteOrder byte_order;
  bool is_signed;
  double factor;  ///< physical = raw * factor + offset
  double offset;
  double minimum;  ///< physical range, as in the DBC [min|max]
  double maximum;
  const char* unit;
  Reserved reserved;
};

}  // namespace dp::protocol
