// BusFaultInjector: the bus faults of a fault timeline (issue 13) applied to the real (v)can
// interfaces of a HIL run, by the tools a test engineer would use: `tc qdisc ... netem` for
// frame loss, delay (with jitter: reordering) and corruption, `ip link set ... down` for an
// interface that goes down, can-utils' `cangen` as the babbling node, and `cansend` writing the
// error frames a driver reports for a bus-off of the DP controller's own CAN controller (error
// passive, bus-off, restarted). On vcan an error frame reaches every socket of the interface
// with an error mask; dp-plant-node's own sockets subscribe to none (on a real bus they are
// local to the controller that has them), so the drives and sensors are not the node in error.
// dp-plant-node runs it beside the plant, on plant time; it needs root (CAP_NET_ADMIN), as in the
// HIL VM.
//
// A fault that cannot be applied or removed (tool missing, not permitted) is an error the run
// stops on: an injection that silently did not happen would let a test pass for nothing.
// A delay ends with its delay set to zero, and its qdisc is deleted once the frames it held have
// gone out (deleting it at once would drop them: a loss the fault did not ask for).
// Bus faults on one bus must not overlap in time when both use the interface's qdisc (one
// netem per interface), and no other fault may overlap an interface_down; refused at
// construction. O(faults) per poll.
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <string>
#include <vector>

#include "sim_host/faults/fault_timeline.hpp"

namespace dp::sim {

struct BusFaultEvent {
  double t_s{0.0};
  std::size_t fault{0U};  ///< index into the timeline
  bool started{false};
  std::string command;  ///< what was run ("tc qdisc replace dev vcan0 root netem loss 30%")
};

class BusFaultInjector {
 public:
  /// Takes the bus faults of `timeline` (other faults are the plant's FaultInjector's).
  /// Throws std::invalid_argument naming the fault when two overlap on one bus.
  BusFaultInjector(const faults::FaultTimeline& timeline, std::string sensor_interface,
                   std::string control_interface);
  ~BusFaultInjector();  ///< removes what is still applied (qdisc, link down, babbler)
  BusFaultInjector(const BusFaultInjector&) = delete;
  BusFaultInjector& operator=(const BusFaultInjector&) = delete;
  BusFaultInjector(BusFaultInjector&&) = delete;  // owns a running babbler process
  BusFaultInjector& operator=(BusFaultInjector&&) = delete;

  [[nodiscard]] bool empty() const { return faults_.empty(); }
  /// Starts and clears faults due at plant time `t_s`. Returns "" or why a tool failed (the
  /// caller stops the run).
  [[nodiscard]] std::string poll(double t_s);
  [[nodiscard]] const std::vector<BusFaultEvent>& events() const { return events_; }
  [[nodiscard]] const faults::Fault& fault(std::size_t i) const { return timeline_.faults[i]; }

 private:
  struct Active {
    std::size_t index{0U};  ///< into timeline_.faults
    bool started{false};
    bool cleared{false};
    pid_t babbler{-1};
    double remove_at_s{-1.0};  ///< a cleared delay's qdisc, deleted once drained; < 0: none
    bool bus_off_sent{false};  ///< bus_off: past its passive_s, CAN_ERR_BUSOFF written
  };
  static constexpr double kDrainMargin_s = 1.0;  ///< beyond the longest delay a frame got
  [[nodiscard]] std::vector<std::string> remove_argv(const Active& a) const;
  [[nodiscard]] const std::string& interface_of(const faults::Fault& f) const;
  [[nodiscard]] std::string start(Active& a, double t_s);
  [[nodiscard]] std::string clear(Active& a, double t_s);
  [[nodiscard]] std::string send_bus_off(Active& a, double t_s);

  faults::FaultTimeline timeline_;
  std::string sensor_if_;
  std::string control_if_;
  std::vector<Active> faults_;
  std::vector<BusFaultEvent> events_;
};

}  // namespace dp::sim
