// BusFaultChannel: the bus faults of a fault timeline acted out on a SIL memory bus (issue 13),
// as the HIL acts them out on vcan with tc netem and cangen (sim_host/can_node/
// bus_fault_injector.hpp), so one timeline file means the same in dp-sim and in HIL:
//   frame_loss     each frame is lost with `percent` % (independent draws, as netem's loss)
//   frame_delay    each frame is held delay_ms +- jitter_ms (uniform, netem's default
//                  distribution) and comes out when due, so a jitter reorders; the frames still
//                  held when the fault ends come out on time (the HIL drains netem's queue too)
//   frame_corrupt  with `percent` % one bit is flipped, uniform over the identifier's and the
//                  data's bits (vcan has no CAN CRC to catch it, nor has this bus); a flipped
//                  identifier bit makes a frame of another identifier
//   babbler        a node that is not attached floods `id` at `rate_hz` with random data
//   interface_down not the medium's: the loop takes every node of the bus down (down_at)
//   bus_off        not the medium's either: a DP controller's own CAN controller (its
//                  `instance`) reports error passive, then bus-off, then its restart
//                  (port_state_at); the loop sets that node's state, as SocketCanBus reads it
//                  from error frames
// And a split (the SIL controller event control_bus_split, not a timeline fault: vcan has no
// cable to cut): the bus cut into two segments, each node hearing only its own side's frames
// (reaches). The plant's one node for all drives is on each drive's side frame by frame.
// Bus time is the lock-step clock, which is plant time in dp-sim. Seeded: a run repeats.
// Everything the channel does to a frame is counted (counters()).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include "hal/can/memory_bus.hpp"
#include "sim_host/faults/fault_timeline.hpp"

namespace dp::sil {

class BusFaultChannel final : public hal::MemoryBusChannel {
 public:
  struct Counters {
    std::uint64_t carried{0};    ///< frames the nodes sent through the channel
    std::uint64_t lost{0};       ///< frame_loss
    std::uint64_t corrupted{0};  ///< frame_corrupt
    std::uint64_t delayed{0};    ///< frame_delay: held, and released when due
    std::uint64_t babbled{0};    ///< babbler frames put on the bus
  };

  /// Takes the timeline's faults on `bus` (UnitKind::kSensorBus or kControlBus). O(faults).
  BusFaultChannel(const faults::FaultTimeline& timeline, faults::UnitKind bus, std::uint64_t seed);

  /// O(faults + log held).
  bool carry(Carried& c, TimeNs now_ns) noexcept override;
  /// O(faults + log held) per frame released.
  bool next_due(TimeNs now_ns, Carried& out) noexcept override;

  /// A bus cut into two segments: side 0 or 1 per node (attach order), kTap for a node that
  /// hears both (a test instrument); the node `drives_node` stands for every drive, drive k on
  /// side 1 when bit k of `far_drives` is set.
  static constexpr std::uint8_t kTap = 2U;
  static constexpr std::size_t kMaxSplitNodes = 8U;
  struct Split {
    bool on{false};
    std::array<std::uint8_t, kMaxSplitNodes> node_side{};
    std::size_t drives_node{kNoSender};
    std::uint32_t far_drives{0U};
  };
  /// Sets (or, with on = false, heals) the split. O(1).
  void set_split(const Split& s) noexcept { split_ = s; }
  /// While split, a frame reaches only nodes on its sender's side (and taps); a frame of the
  /// drives node is on its drive's side, and reaches the drives node only from that side.
  /// Babbler frames (no sender) reach every node. O(1).
  [[nodiscard]] bool reaches(const Carried& c, std::size_t receiver,
                             TimeNs now_ns) const noexcept override;
  /// Frames a split kept from a node (per receiver not reached).
  [[nodiscard]] std::uint64_t split_blocked() const noexcept { return split_blocked_; }

  [[nodiscard]] bool empty() const noexcept { return faults_.empty(); }
  /// An interface_down of this bus holds at `t_s`. O(faults).
  [[nodiscard]] bool down_at(double t_s) const noexcept;
  /// The state a bus_off of this bus gives controller `instance`'s port at `t_s`:
  /// kErrorPassive for its passive_s, then kBusOff; kActive without one. O(faults).
  [[nodiscard]] hal::CanBusState port_state_at(double t_s, std::uint8_t instance) const noexcept;
  [[nodiscard]] const Counters& counters() const noexcept { return counters_; }

 private:
  struct Held {
    TimeNs due_ns{0};
    std::uint64_t order{0};  ///< ties in send order
    Carried carried{};
  };
  struct Later {
    bool operator()(const Held& a, const Held& b) const noexcept {
      return a.due_ns != b.due_ns ? a.due_ns > b.due_ns : a.order > b.order;
    }
  };
  /// The side of node `n` for frame `f`; kTap for either. O(1).
  [[nodiscard]] std::uint8_t side_of(std::size_t n, const hal::CanFrame& f) const noexcept;
  [[nodiscard]] const faults::Fault* active(faults::FaultKind kind, double t_s) const noexcept;
  [[nodiscard]] double uniform() noexcept {
    return std::uniform_real_distribution<>(0.0, 1.0)(rng_);
  }

  std::vector<faults::Fault> faults_;
  std::vector<TimeNs> next_babble_ns_;  ///< per fault; babblers only
  std::vector<Held> held_;              ///< a min-heap on due time
  std::uint64_t order_{0};
  std::mt19937_64 rng_;
  Counters counters_{};
  Split split_{};
  mutable std::uint64_t split_blocked_{0};
};

}  // namespace dp::sil
