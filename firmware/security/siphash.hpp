// SipHash-2-4 (Aumasson and Bernstein, "SipHash: a fast short-input PRF", INDOCRYPT 2012): a
// keyed pseudo-random function built for short messages, used here as the MAC of authenticated
// control-bus frames (frame_auth.hpp). 128-bit key, 64-bit output. No heap, no table, constant
// time in the key and data (only the length changes the work). Checked against the authors' 64
// vectors (tests/unit/security/siphash_test.cpp).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace dp::security {

using SipKey = std::array<std::uint8_t, 16>;

/// SipHash-2-4 of `len` bytes at `data` under `key`; the 64-bit result is the little-endian
/// reading of the 8 output bytes of the reference implementation. O(len).
[[nodiscard]] std::uint64_t siphash24(const SipKey& key, const std::uint8_t* data,
                                      std::size_t len) noexcept;

}  // namespace dp::security
