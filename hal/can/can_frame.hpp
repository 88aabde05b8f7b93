// CanFrame: one classic CAN frame as the firmware sees it, independent of the OS backend.
#pragma once

#include <array>
#include <cstdint>

#include "hal/base/time.hpp"

namespace dp::hal {

inline constexpr std::uint32_t kCanStdIdMask = 0x7FFU;
inline constexpr std::uint32_t kCanExtIdMask = 0x1FFF'FFFFU;
inline constexpr std::uint8_t kCanMaxDlc = 8U;

struct CanFrame {
  std::uint32_t id{0};   ///< 11-bit (standard) or 29-bit (extended) identifier, no flag bits.
  bool extended{false};  ///< 29-bit identifier (NMEA 2000 uses these).
  std::uint8_t dlc{0};   ///< Payload length in bytes, 0..8.
  std::array<std::uint8_t, kCanMaxDlc> data{};

  /// True when the identifier fits its format and the length is 0..8. O(1).
  [[nodiscard]] constexpr bool valid() const noexcept {
    return dlc <= kCanMaxDlc && id <= (extended ? kCanExtIdMask : kCanStdIdMask);
  }
};

/// A received frame with the time the backend took it off the bus (monotonic, HAL clock).
struct CanRxFrame {
  CanFrame frame{};
  TimeNs timestamp_ns{0};
  /// The receive queue dropped frames just before this one (the kernel's SO_RXQ_OVFL count grew
  /// with it; MemoryBus: its queue was full): a stream's counter may have a gap of unknown
  /// length here (16 + k lost frames look like k to a 4-bit counter).
  bool after_overflow{false};
};

}  // namespace dp::hal
