// SocketCanBus: the Linux SocketCAN backend of CanBus.
//
// One raw CAN socket bound to one interface, non-blocking, with kernel-side acceptance filters,
// error frames subscribed, and kernel RX-overflow reporting (SO_RXQ_OVFL). Transmission goes
// through a fixed-capacity TxQueue with a deadline per frame.
//
// Policies (documented for the operator manual):
// - EAGAIN / ENOBUFS on write: the kernel queue or socket buffer is full. The frame stays queued
//   ("send later", counted in tx_deferred) and is retried on the next flush() until its deadline.
// - Bus-off (error frame CAN_ERR_BUSOFF): state() becomes kBusOff, nothing is written, queued
//   frames expire by deadline. The controller restart (CAN_ERR_RESTARTED, or CAN_ERR_CRTL_ACTIVE)
//   returns the state to kActive; restarting the controller itself is the OS's job
//   (`ip link set canX type can restart-ms N`), not the firmware's.
// - ENETDOWN / ENODEV / ENXIO: state() becomes kDown; frames stay queued until their deadline;
//   the first successful read or write returns the state to kActive.
// - Any other write error drops that frame (tx_io_errors).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/can/can_bus.hpp"
#include "hal/can/tx_queue.hpp"
#include "hal/time/clock.hpp"

namespace dp::hal {

/// Accepts frames with (received_id & mask) == (id & mask) and the given frame format.
struct SocketCanFilter {
  std::uint32_t id{0};
  std::uint32_t mask{0};
  bool extended{false};
};

struct SocketCanConfig {
  static constexpr std::size_t kMaxFilters = 16U;
  std::array<char, 16> interface {};  ///< IFNAMSIZ = 16, NUL-terminated.
  std::array<SocketCanFilter, kMaxFilters> filters{};
  std::size_t filter_count{0U};    ///< 0 = accept every data frame.
  bool receive_own_frames{false};  ///< CAN_RAW_RECV_OWN_MSGS (for tests and bus monitors).
  int send_buffer_bytes{0};        ///< SO_SNDBUF; 0 = kernel default.
  /// Subscribe to every error class (CAN_RAW_ERR_FILTER). false only for a node that stands
  /// for other controllers on a shared virtual bus (the HIL plant: an error frame injected on
  /// vcan reaches every socket there, where on a real bus it is local to its controller).
  bool error_frames{true};

  /// Copies name into interface; kInvalidArgument if it does not fit. O(len).
  Status set_interface(const char* name) noexcept;
  /// Appends a filter; kCapacityExceeded beyond kMaxFilters. O(1).
  Status add_filter(const SocketCanFilter& filter) noexcept;
};

class SocketCanBus final : public CanBus {
 public:
  static constexpr std::size_t kTxCapacity = 64U;

  SocketCanBus() = default;
  ~SocketCanBus() override;
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;
  SocketCanBus(SocketCanBus&&) = delete;
  SocketCanBus& operator=(SocketCanBus&&) = delete;

  /// Opens and binds the socket (initialisation phase). The clock timestamps received frames.
  /// On failure nothing stays open and last_errno() tells why. O(filter_count).
  Status open(const SocketCanConfig& config, const Clock& clock) noexcept;
  void close() noexcept;
  [[nodiscard]] bool is_open() const noexcept { return fd_ >= 0; }

  /// O(kTxCapacity).
  Status send(const CanFrame& frame, TimeNs deadline_ns) noexcept override;
  /// O(kTxCapacity^2) worst case (kTxCapacity writes, each followed by an O(kTxCapacity) pop).
  Status flush(TimeNs now_ns) noexcept override;
  /// One recvmsg() per data frame; error frames in between are consumed. O(1) per frame read.
  Status receive(CanRxFrame& out) noexcept override;

  [[nodiscard]] CanBusState state() const noexcept override { return state_; }
  [[nodiscard]] const CanBusStats& stats() const noexcept override { return stats_; }
  [[nodiscard]] std::size_t tx_queued() const noexcept { return tx_queue_.size(); }
  /// errno of the last failed system call (0 if none). For diagnostics only.
  [[nodiscard]] int last_errno() const noexcept { return last_errno_; }
  /// The socket, for poll()/epoll by the application's loop; -1 when closed.
  [[nodiscard]] int fd() const noexcept { return fd_; }

 private:
  void handle_error_frame(std::uint32_t err_class,
                          const std::array<std::uint8_t, kCanMaxDlc>& data) noexcept;
  void note_link_up() noexcept;

  int fd_{-1};
  const Clock* clock_{nullptr};
  CanBusState state_{CanBusState::kActive};
  std::uint32_t kernel_drops_seen_{0U};
  bool overflow_pending_{false};  ///< drops seen, not yet told with a returned frame
  int last_errno_{0};
  CanBusStats stats_{};
  TxQueue<kTxCapacity> tx_queue_{};
};

}  // namespace dp::hal
