// Status: the result of every fallible call in firmware/ and hal/.
//
// The enum itself is [[nodiscard]], so any function returning it warns (an error under
// -Werror) when a caller ignores the result.
#pragma once

#include <cstdint>

namespace dp {

enum class [[nodiscard]] Status : std::uint8_t{
    kOk = 0,
    kWouldBlock,  ///< Nothing to do now, retry later (empty RX queue, full TX queue in kernel).
    kInvalidArgument,   ///< The caller passed something out of range; nothing was changed.
    kNotInitialised,    ///< Called before a successful init().
    kCapacityExceeded,  ///< A fixed-size container is full; the item was rejected and counted.
    kDeadlineExpired,   ///< A frame or message became stale before it could be used or sent.
    kIoError,           ///< The operating system reported an error (errno kept by the caller).
    kBusOff,            ///< The CAN controller is bus-off; transmission is suspended.
    kNotFinite,         ///< A NaN or infinity reached an input; it was rejected.
    kTimeout,           ///< A source went silent for longer than its timeout.
};

/// Short, stable name for logs and the operator CLI. O(1).
[[nodiscard]] constexpr const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::kOk:
      return "ok";
    case Status::kWouldBlock:
      return "would_block";
    case Status::kInvalidArgument:
      return "invalid_argument";
    case Status::kNotInitialised:
      return "not_initialised";
    case Status::kCapacityExceeded:
      return "capacity_exceeded";
    case Status::kDeadlineExpired:
      return "deadline_expired";
    case Status::kIoError:
      return "io_error";
    case Status::kBusOff:
      return "bus_off";
    case Status::kNotFinite:
      return "not_finite";
    case Status::kTimeout:
      return "timeout";
  }
  return "unknown";
}

[[nodiscard]] constexpr bool ok(Status s) noexcept {
  return s == Status::kOk;
}

}  // namespace dp
