// MemoryBus: an in-memory CAN bus for unit tests and in-process SIL. Every node attached to a
// MemoryBusSegment sees the frames the others send (not its own, like a raw socket without
// CAN_RAW_RECV_OWN_MSGS). Fixed capacity, no heap; a full receive queue drops the frame and
// counts it in that node's rx_kernel_drops, as the kernel would.
#pragma once

#include <array>
#include <cstddef>

#include "hal/can/can_bus.hpp"
#include "hal/can/tx_queue.hpp"

namespace dp::hal {

template <std::size_t MaxNodes, std::size_t RxCapacity>
class MemoryBusSegment;

/// What the medium does to a segment's frames: SIL bus faults (loss, delay, corruption, a
/// babbling node; sim_host/sil/bus_fault_channel.hpp). Without one a segment is a perfect bus.
class MemoryBusChannel {
 public:
  static constexpr std::size_t kNoSender = static_cast<std::size_t>(-1);  ///< a node not attached
  /// A frame on the medium and the index of the node that sent it: every other node gets it.
  struct Carried {
    CanFrame frame{};
    std::size_t sender{kNoSender};
  };
  /// Frame `c`, sent at `now_ns`: true to deliver it now (the channel may have altered it),
  /// false when the channel took it (lost, or held to be released later by next_due).
  virtual bool carry(Carried& c, TimeNs now_ns) noexcept = 0;
  /// A frame due by `now_ns`, held earlier or sent by a node the channel plays: true with `out`
  /// set, false when none is due.
  virtual bool next_due(TimeNs now_ns, Carried& out) noexcept = 0;
  /// Whether frame `c` reaches node `receiver` at `now_ns` (a bus cut into two segments: a
  /// node hears only its own side). Every node by default.
  [[nodiscard]] virtual bool reaches(const Carried& c, std::size_t receiver,
                                     TimeNs now_ns) const noexcept {
    (void)c;
    (void)receiver;
    (void)now_ns;
    return true;
  }
  virtual ~MemoryBusChannel() = default;

 protected:
  MemoryBusChannel() = default;
  MemoryBusChannel(const MemoryBusChannel&) = default;
  MemoryBusChannel& operator=(const MemoryBusChannel&) = default;
  MemoryBusChannel(MemoryBusChannel&&) = default;
  MemoryBusChannel& operator=(MemoryBusChannel&&) = default;
};

template <std::size_t RxCapacity>
class MemoryBusNode final : public CanBus {
 public:
  /// O(1).
  Status send(const CanFrame& frame, TimeNs deadline_ns) noexcept override {
    if (!frame.valid()) {
      stats_.tx_rejected_invalid.increment();
      return Status::kInvalidArgument;
    }
    const Status st = tx_.push(TxItem{frame, deadline_ns});
    if (st != Status::kOk) {
      stats_.tx_queue_full.increment();
    }
    return st;
  }
  /// Frames leave the node when the segment delivers them (MemoryBusSegment::deliver).
  Status flush(TimeNs now_ns) noexcept override {
    stats_.tx_expired.add(static_cast<std::uint32_t>(tx_.drop_expired(now_ns)));
    return Status::kOk;
  }
  /// O(1).
  Status receive(CanRxFrame& out) noexcept override {
    if (rx_count_ == 0U) {
      return Status::kWouldBlock;
    }
    out = rx_[rx_head_];
    if (stamp_at_receive_) {
      out.timestamp_ns = segment_now_ns_;
    }
    rx_head_ = (rx_head_ + 1U) % RxCapacity;
    --rx_count_;
    stats_.rx_frames.increment();
    return Status::kOk;
  }
  [[nodiscard]] CanBusState state() const noexcept override { return state_; }
  [[nodiscard]] const CanBusStats& stats() const noexcept override { return stats_; }
  /// Test hook: a node can be taken "down" (frames to and from it are lost and counted).
  void set_state(CanBusState s) noexcept { state_ = s; }
  /// Test hook: received frames carry the time of the segment's latest deliver() instead of
  /// their own delivery's, as SocketCanBus stamps a frame when it reads it: a backlog read
  /// after a stall then looks fresh, as it does to dpfw. O(1).
  void stamp_at_receive(bool on) noexcept { stamp_at_receive_ = on; }
  /// Test hook, a receive fault of this node only (a transceiver whose receive path failed, a
  /// filter or key fault): frames for which `lost` is true never reach it, while what it sends
  /// still goes out. nullptr: none. The node cannot see them; rx_blocked() counts them. O(1).
  using ReceiveFault = bool (*)(const CanFrame&) noexcept;
  void set_receive_fault(ReceiveFault lost) noexcept { receive_fault_ = lost; }
  [[nodiscard]] std::uint32_t rx_blocked() const noexcept { return rx_blocked_.value(); }

 private:
  template <std::size_t, std::size_t>
  friend class MemoryBusSegment;

  void accept(const CanRxFrame& f) noexcept {
    if (receive_fault_ != nullptr && receive_fault_(f.frame)) {
      rx_blocked_.increment();
      return;
    }
    if (rx_count_ == RxCapacity) {
      stats_.rx_kernel_drops.increment();
      dropped_ = true;
      return;
    }
    CanRxFrame& slot = rx_[(rx_head_ + rx_count_) % RxCapacity];
    slot = f;
    slot.after_overflow = dropped_;  // as the kernel tells SO_RXQ_OVFL with the next frame
    dropped_ = false;
    ++rx_count_;
  }

  TxQueue<64> tx_{};
  std::array<CanRxFrame, RxCapacity> rx_{};
  std::size_t rx_head_{0U};
  std::size_t rx_count_{0U};
  bool dropped_{false};  ///< frames dropped since the last one queued
  bool stamp_at_receive_{false};
  ReceiveFault receive_fault_{nullptr};
  EventCounter rx_blocked_{};  ///< frames the receive fault kept from this node
  TimeNs segment_now_ns_{0};   ///< the segment's latest deliver()
  CanBusState state_{CanBusState::kActive};
  CanBusStats stats_{};
};

template <std::size_t MaxNodes, std::size_t RxCapacity = 256>
class MemoryBusSegment {
 public:
  using Node = MemoryBusNode<RxCapacity>;

  /// Connects a node. kCapacityExceeded beyond MaxNodes. O(1).
  Status attach(Node& node) noexcept {
    if (count_ == MaxNodes) {
      return Status::kCapacityExceeded;
    }
    nodes_[count_++] = &node;
    return Status::kOk;
  }

  /// The medium between the nodes (nullptr: a perfect bus). Not owned; outlives the segment's
  /// use. O(1).
  void set_channel(MemoryBusChannel* channel) noexcept { channel_ = channel; }

  /// Moves every queued, unexpired frame of every node to all other nodes (those the channel
  /// lets it reach), in arbitration
  /// order per sender; with a channel, first the frames it releases by now, then the new ones
  /// through it. O(nodes^2 * frames).
  void deliver(TimeNs now_ns) noexcept {
    for (std::size_t j = 0U; j < count_; ++j) {
      nodes_[j]->segment_now_ns_ = now_ns;
    }
    MemoryBusChannel::Carried c{};
    while (channel_ != nullptr && channel_->next_due(now_ns, c)) {
      broadcast(c, now_ns);
    }
    for (std::size_t i = 0U; i < count_; ++i) {
      Node& src = *nodes_[i];
      src.stats_.tx_expired.add(static_cast<std::uint32_t>(src.tx_.drop_expired(now_ns)));
      while (!src.tx_.empty()) {
        c = MemoryBusChannel::Carried{src.tx_.front().frame, i};
        src.tx_.pop();
        if (src.state_ == CanBusState::kDown || src.state_ == CanBusState::kBusOff) {
          src.stats_.tx_io_errors.increment();
          continue;
        }
        src.stats_.tx_frames.increment();
        if (channel_ == nullptr || channel_->carry(c, now_ns)) {
          broadcast(c, now_ns);
        }
      }
    }
  }

 private:
  void broadcast(const MemoryBusChannel::Carried& c, TimeNs now_ns) noexcept {
    // A bus-off controller takes no part in the bus (ISO 11898-1): it receives nothing either.
    for (std::size_t j = 0U; j < count_; ++j) {
      if (j != c.sender && nodes_[j]->state_ != CanBusState::kDown &&
          nodes_[j]->state_ != CanBusState::kBusOff &&
          (channel_ == nullptr || channel_->reaches(c, j, now_ns))) {
        nodes_[j]->accept(CanRxFrame{c.frame, now_ns});
      }
    }
  }

  std::array<Node*, MaxNodes> nodes_{};
  std::size_t count_{0U};
  MemoryBusChannel* channel_{nullptr};
};

}  // namespace dp::hal
