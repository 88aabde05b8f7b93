// CanBus: the abstract bus the protocol layer talks to (as in ODrive's CAN layer, the protocol
// class never sees the OS). Backends: SocketCanBus (Linux), and in tests/sim an in-memory bus.
//
// Every transmitted frame carries a deadline (as in libcanard): a frame still unsent at its
// deadline is dropped and counted, never sent late.
#pragma once

#include <cstdint>

#include "hal/base/event_counter.hpp"
#include "hal/base/status.hpp"
#include "hal/base/time.hpp"
#include "hal/can/can_frame.hpp"

namespace dp::hal {

/// Controller state as far as the backend can tell from error frames and the OS.
enum class CanBusState : std::uint8_t {
  kActive = 0,    ///< Normal operation.
  kErrorWarning,  ///< Error counters above the warning level (still transmitting).
  kErrorPassive,  ///< Error passive (still transmitting, cannot signal errors actively).
  kBusOff,        ///< Bus-off: transmission suspended until the controller restarts.
  kDown,          ///< Interface down or gone (ENETDOWN / ENODEV).
};

[[nodiscard]] constexpr const char* to_string(CanBusState s) noexcept {
  switch (s) {
    case CanBusState::kActive:
      return "active";
    case CanBusState::kErrorWarning:
      return "error_warning";
    case CanBusState::kErrorPassive:
      return "error_passive";
    case CanBusState::kBusOff:
      return "bus_off";
    case CanBusState::kDown:
      return "down";
  }
  return "unknown";
}

/// Counters never decrease (EventCounter). They describe everything that happened to frames.
struct CanBusStats {
  EventCounter tx_frames;            ///< Written to the OS.
  EventCounter tx_deferred;          ///< Write refused with EAGAIN/ENOBUFS, kept for later.
  EventCounter tx_expired;           ///< Dropped: deadline passed before it could be written.
  EventCounter tx_queue_full;        ///< Rejected by send(): the TX queue was full.
  EventCounter tx_rejected_invalid;  ///< Rejected by send(): bad id or length.
  EventCounter tx_io_errors;         ///< Write failed with another errno (frame dropped).
  EventCounter rx_frames;            ///< Data frames delivered to the caller.
  EventCounter rx_kernel_drops;      ///< Frames the kernel dropped because our socket was full.
  EventCounter rx_malformed;         ///< Reads that were not a whole classic CAN frame.
  EventCounter rx_io_errors;         ///< Reads that failed with an unexpected errno.
  EventCounter error_frames;         ///< Error frames received (all classes).
  EventCounter bus_off_events;       ///< Transitions into bus-off.
  EventCounter restarts;             ///< Controller restarts seen after bus-off.
  EventCounter controller_problems;  ///< Error-warning/passive/overflow reports.
  EventCounter protocol_violations;  ///< Bit/form/stuff errors reported.
  EventCounter tx_timeouts;          ///< Controller TX timeouts reported.
  EventCounter ack_errors;           ///< No ACK (alone on the bus or transceiver problem).
};

class CanBus {
 public:
  CanBus() = default;
  CanBus(const CanBus&) = delete;
  CanBus& operator=(const CanBus&) = delete;
  CanBus(CanBus&&) = delete;
  CanBus& operator=(CanBus&&) = delete;
  virtual ~CanBus() = default;

  /// Queues a frame for transmission until deadline_ns (HAL clock). kCapacityExceeded if the
  /// queue is full, kInvalidArgument for a malformed frame; both are counted.
  virtual Status send(const CanFrame& frame, TimeNs deadline_ns) noexcept = 0;

  /// Writes queued frames to the bus, dropping (and counting) those past their deadline.
  /// kWouldBlock if the OS pushed back and frames remain queued.
  virtual Status flush(TimeNs now_ns) noexcept = 0;

  /// Takes one received data frame. kWouldBlock when none is pending. Error frames are consumed
  /// here: they update state() and the counters, and are not returned.
  virtual Status receive(CanRxFrame& out) noexcept = 0;

  [[nodiscard]] virtual CanBusState state() const noexcept = 0;
  [[nodiscard]] virtual const CanBusStats& stats() const noexcept = 0;
};

}  // namespace dp::hal
