// A redundant pair of controllers (issue 13; IMO MSC.1/Circ.1580 DP class 2: the controller is
// no single point of failure). Two dpfw instances, A and B, on the same buses: both decode every
// frame, run the observer, the modes, the controller and the allocation every cycle; only the
// active one sends commands and the panel's frames. Each sends its state (DpRedundancyA/B,
// authenticated) every cycle; the arbiter below decides this instance's role from its own health
// and the peer's last verified state. The rules (firmware/app/README.md, "Redundant pair"):
//
//   listening  at start and after this instance stalled (a cycle gap longer than the peer
//              timeout: the peer may have taken over meanwhile). Commands nothing. Follows an
//              active peer heard since it began listening, or a peer whose verified commands
//              it hears (-> standby); otherwise, once its window is over, claims (A at
//              listen_ns, B one peer timeout later, so two that start together do not both
//              claim).
//   standby    takes over (-> active) when the peer has been silent for the peer timeout (no
//              state on either bus and no verified command of it heard), or is not active (it
//              yielded) and this instance is the one to command: healthier than the peer, or A
//              when both are equally healthy, or the peer heard on the sensor bus alone (its
//              commands reach none of this one's drives).
//   active     yields (-> standby) to an active peer when both are active (a partition healed)
//              and the peer is healthier, or equally healthy and A; yields to a standby that
//              has been healthier than this instance for 3 cycles (this one lost its own
//              references, or cannot control); yields when it is unable and has heard no
//              drive for 2 periods (its receive path failed: it cannot hear a peer or a
//              drive), or when it has heard neither a drive nor the peer for 2
//              periods (a split left it with the panel alone). Break before make: the peer claims
//              only after it has seen this one yield, so both never command at once.
//   An instance that is unable (it could not hold the ship: no estimate, no drive heard), or
//   deaf (no drive heard for 2 periods), never claims or takes over: it waits, listening or
//   standby, until it is able and hears a drive.
//
// Partitions (2026-12-24): an instance that does not receive its peer's state while the
// peer's verified thruster commands reach it knows that the peer commands; it does not claim
// (before, both commanded) and reports itself degraded (it cannot follow the peer's setpoint).
// An instance whose control bus receive path failed hears no drive: it is unable, so it claims
// nothing, and an active one in that state yields. A control bus cut into two segments
// (2026-12-25): the peer falls silent in the same cycles as the drives on its side, while this
// instance's side still talks; the peer is there and commands those drives, so this instance
// claims nothing (before, each commanded its side). The second path (2026-12-25): each state goes
// on the sensor bus too, so the peer is heard there through a cut (a standby restarted during
// one follows it), and a peer silent on both buses is gone even when drives' nodes went with it
// (with the control bus alone that was taken for a split, and nothing took over).
//
// Health is a level (RedundancyHealth: unable, degraded, full), so a standby with every
// reference takes over from an active one in dead reckoning on its own sensor bus fault, while
// a fault both see alike (every GNSS lost) moves nothing.
#pragma once

#include <cstdint>

#include "firmware/app/inputs.hpp"
#include "hal/base/event_counter.hpp"
#include "hal/base/status.hpp"
#include "hal/base/time.hpp"

namespace dp::app {

/// Sources of the defaults: firmware/config/dpfw_defaults.json.
struct RedundancyConfig {
  /// false: a single instance, always active, no DpRedundancy frame.
  bool enabled{false};
  std::uint8_t instance{0U};  ///< 0 = A, 1 = B (protocol::kIdDpRedundancyBase + instance)
  /// The peer counts as silent this long after its last verified state. The takeover time after
  /// the active one fell silent is at most this plus one period. (0, 1 s - period].
  TimeNs peer_timeout_ns{400 * kNsPerMs};
  /// How long a starting instance listens before it claims with no active peer heard. > 0.
  TimeNs listen_ns{1 * kNsPerS};
  /// Each instance also sends its state (the same authenticated frames) on the sensor bus: a
  /// second path, so a control bus cut between the two is told from the peer's death.
  bool state_on_sensor_bus{true};
};

struct RedundancyCounters {
  EventCounter peer_frames;  ///< verified peer states taken in
  EventCounter claims;       ///< -> active with no commanding peer (start, after a stall)
  EventCounter takeovers;    ///< standby -> active from a peer that was commanding
  EventCounter yields;       ///< active -> standby
  EventCounter stalls;       ///< own cycle gaps longer than the peer timeout (-> listening)
  EventCounter both_active;  ///< cycles that found the peer active while this one was
  EventCounter peer_lost;    ///< heard -> silent transitions of the peer
  /// cycles without the peer's state while its verified commands were heard (not claimed)
  EventCounter commands_without_state;
  EventCounter unable_waits;   ///< cycles that would have claimed but this instance was unable
  EventCounter deaf_waits;     ///< cycles that would have claimed, no drive heard (deaf)
  EventCounter unable_yields;  ///< active -> standby: unable and deaf (no drive heard)
  /// cycles that would have claimed on silence, but drives fell silent with the peer (a split)
  EventCounter split_waits;
  /// active -> standby: able, but neither a drive nor the peer heard for 2 periods (cut off)
  EventCounter cut_off_yields;
};

class RedundancyArbiter {
 public:
  /// kInvalidArgument for an instance beyond B or a timeout out of range. O(1).
  [[nodiscard]] Status init(const RedundancyConfig& cfg, TimeNs period_ns) noexcept;

  /// Once per cycle, after the frames of the cycle were decoded into `peer`: this instance's
  /// role for the cycle. `self`: how well this instance could hold the ship now (DpNode:
  /// unable without a valid estimate, controller and allocation, control bus or thruster;
  /// degraded in DP degraded's conditions). `peer_command_ns`: when a thruster command that
  /// another dpfw sent (its authenticator verified) was last received, -1: never; a node that
  /// commands is there, whether or not its state reaches this one. `bus_heard_ns`: when this
  /// instance last received a drive's frame on the control bus (DpNode: a thruster's feedback,
  /// which every drive sends each period; -1: never): a claim on the peer's silence needs a
  /// drive heard within 2 periods (a deaf node hears everyone silent), and an unable active
  /// one that hears no drive yields (its commands reach none: a receive path failed, or a
  /// split left it with the panel alone).
  /// `drives_cut_with_peer`: drives this instance heard fell silent together with the peer
  /// while others are still heard (DpNode): the control bus is cut between this instance and
  /// the peer, which still commands its side, so no claim on the peer's silence.
  /// `peer_via_sensor`: the peer's state as the second path (the sensor bus) brings it, nullptr:
  /// no second path. The peer is heard when either path brings its state, and the newer of the
  /// two is the one acted on; `peer` (the control bus's) alone tells whether the peer fell
  /// silent on the control bus together with the drives (the cut-off rule). O(1).
  RedundancyRole step(TimeNs now_ns, const Slot<PeerState>& peer, RedundancyHealth self,
                      TimeNs peer_command_ns, TimeNs bus_heard_ns,
                      bool drives_cut_with_peer = false,
                      const Slot<PeerState>* peer_via_sensor = nullptr) noexcept;

  [[nodiscard]] RedundancyRole role() const noexcept { return role_; }
  /// The peer's state was heard within the peer timeout (and, while listening, since this
  /// instance began to listen). O(1).
  [[nodiscard]] bool peer_alive() const noexcept { return peer_alive_; }
  /// The peer's state this step acted on: the newer of the two paths' (default while never
  /// heard). O(1).
  [[nodiscard]] const PeerState& peer() const noexcept { return peer_; }
  /// When this instance last took over from a commanding peer (-1: never).
  [[nodiscard]] TimeNs takeover_ns() const noexcept { return takeover_ns_; }
  /// The peer is silent, or reports itself unable (nothing would take over from this one).
  [[nodiscard]] bool peer_missing() const noexcept { return peer_missing_; }
  /// The peer is missing, or reports a lower health than this instance's (a takeover from it
  /// would lose capability). O(1).
  [[nodiscard]] bool peer_worse() const noexcept { return peer_worse_; }
  /// The peer's verified commands are heard within the peer timeout but its state is not
  /// (a partition of the pair's own frames): this instance could not follow its setpoint. O(1).
  [[nodiscard]] bool peer_state_unheard() const noexcept { return peer_state_unheard_; }
  [[nodiscard]] const RedundancyConfig& config() const noexcept { return cfg_; }
  [[nodiscard]] const RedundancyCounters& counters() const noexcept { return counters_; }

 private:
  void become(RedundancyRole r, TimeNs now_ns) noexcept;
  void listen(TimeNs now_ns, TimeNs window_ns) noexcept;

  RedundancyConfig cfg_{};
  bool initialised_{false};
  RedundancyRole role_{RedundancyRole::kListening};
  TimeNs listen_since_ns_{-1};
  TimeNs listen_window_ns_{0};
  TimeNs last_step_ns_{-1};
  TimeNs takeover_ns_{-1};
  bool peer_alive_{false};
  PeerState peer_{};
  bool peer_missing_{true};
  bool peer_worse_{false};
  bool peer_state_unheard_{false};
  TimeNs able_since_ns_{-1};  ///< since when this instance is able (-1: unable now)
  RedundancyHealth published_health_{RedundancyHealth::kUnable};  ///< the previous step's self
  TimeNs period_ns_{0};
  bool peer_seen_active_{false};   ///< the peer commanded while this one was standby
  TimeNs outranked_since_ns_{-1};  ///< since when the peer reports a higher health (-1: not)
  /// An active instance hands over after a healthier standby was heard this many periods.
  static constexpr TimeNs kFaultHoldPeriods = 3;
  RedundancyCounters counters_{};
};

}  // namespace dp::app
