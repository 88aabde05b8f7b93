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
// Bus time is the lock-step clock, which is plant time in dp-sim. Seeded: a run repeats.
// Everything the channel does to a frame is counted (counters()).
#pragma once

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
};

}  // namespace dp::sil
