// Encoding and decoding of one signal in an 8-byte classic CAN payload, driven only by its
// SignalSpec. All functions are O(length) at worst (bit loop for big-endian), O(1) otherwise.
#pragma once

#include <array>
#include <cstdint>

#include "firmware/protocol/signal_spec.hpp"
#include "hal/base/status.hpp"

namespace dp::protocol {

using Payload = std::array<std::uint8_t, 8>;

enum class SignalState : std::uint8_t {
  kValid,
  kNotAvailable,  ///< NMEA 2000 "not available" code.
  kError,         ///< NMEA 2000 "error" code.
};

struct DecodedSignal {
  double value{0.0};  ///< physical value; 0 unless state == kValid
  SignalState state{SignalState::kValid};
};

/// True if the spec fits the payload (bits inside 0..63) and has a finite, non-zero factor.
[[nodiscard]] bool spec_is_valid(const SignalSpec& spec) noexcept;

/// Raw bits of the signal, zero-extended. O(1) little-endian, O(length) big-endian.
[[nodiscard]] std::uint64_t extract_raw(const SignalSpec& spec, const Payload& data) noexcept;
/// Writes the low `length` bits of raw into the signal's position; other bits untouched.
void insert_raw(const SignalSpec& spec, std::uint64_t raw, Payload& data) noexcept;

/// Raw value with sign extension for signed signals.
[[nodiscard]] std::int64_t extract_signed(const SignalSpec& spec, const Payload& data) noexcept;

/// Physical value, or the NMEA 2000 "not available"/"error" state.
[[nodiscard]] DecodedSignal decode(const SignalSpec& spec, const Payload& data) noexcept;

/// Encodes a physical value, rounding to the nearest raw step. Refuses (and leaves data
/// unchanged) a non-finite value (kNotFinite) or one outside [minimum, maximum] or not
/// representable without using a reserved code (kInvalidArgument).
Status encode(const SignalSpec& spec, double value, Payload& data) noexcept;

/// Writes the NMEA 2000 "not available" (or "error") code. kInvalidArgument if the signal has
/// no reserved codes.
Status encode_not_available(const SignalSpec& spec, Payload& data) noexcept;
Status encode_error(const SignalSpec& spec, Payload& data) noexcept;

}  // namespace dp::protocol
