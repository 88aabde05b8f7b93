#include "firmware/app/redundancy.hpp"

#include <algorithm>

namespace dp::app {

Status RedundancyArbiter::init(const RedundancyConfig& cfg, TimeNs period_ns) noexcept {
  initialised_ = false;
  // The peer timeout leaves at least one period of the 1 s takeover goal for the claim itself.
  if (cfg.instance > 1U || period_ns <= 0 || cfg.peer_timeout_ns <= 0 ||
      cfg.peer_timeout_ns > kNsPerS - period_ns || cfg.peer_timeout_ns < 2 * period_ns ||
      cfg.listen_ns <= 0) {
    return Status::kInvalidArgument;
  }
  cfg_ = cfg;
  period_ns_ = period_ns;
  published_health_ = RedundancyHealth::kUnable;
  peer_seen_active_ = false;
  outranked_since_ns_ = -1;
  role_ = cfg.enabled ? RedundancyRole::kListening : RedundancyRole::kActive;
  listen_since_ns_ = -1;
  listen_window_ns_ = cfg.listen_ns + (cfg.instance == 0U ? 0 : cfg.peer_timeout_ns);
  last_step_ns_ = -1;
  takeover_ns_ = -1;
  peer_alive_ = false;
  peer_ = PeerState{};
  peer_missing_ = cfg.enabled;
  peer_worse_ = false;
  peer_state_unheard_ = false;
  able_since_ns_ = -1;
  initialised_ = true;
  return Status::kOk;
}

void RedundancyArbiter::become(RedundancyRole r, TimeNs now_ns) noexcept {
  if (r == RedundancyRole::kActive && peer_seen_active_) {
    counters_.takeovers.increment();  // from a peer that was commanding
    takeover_ns_ = now_ns;
  } else if (r == RedundancyRole::kActive) {
    counters_.claims.increment();
  } else if (r == RedundancyRole::kStandby && role_ == RedundancyRole::kActive) {
    counters_.yields.increment();
  }
  if (r == RedundancyRole::kActive || r == RedundancyRole::kListening) {
    peer_seen_active_ = false;
  }
  role_ = r;
}

void RedundancyArbiter::listen(TimeNs now_ns, TimeNs window_ns) noexcept {
  role_ = RedundancyRole::kListening;
  peer_seen_active_ = false;
  listen_since_ns_ = now_ns;
  listen_window_ns_ = window_ns;
}

RedundancyRole RedundancyArbiter::step(TimeNs now_ns, const Slot<PeerState>& peer,
                                       RedundancyHealth self, TimeNs peer_command_ns,
                                       TimeNs bus_heard_ns, bool drives_cut_with_peer,
                                       const Slot<PeerState>* peer_via_sensor) noexcept {
  if (!initialised_ || !cfg_.enabled) {
    role_ = RedundancyRole::kActive;
    peer_missing_ = false;
    peer_worse_ = false;
    return role_;
  }
  if (listen_since_ns_ < 0) {
    listen_since_ns_ = now_ns;  // the first cycle starts the start-up window
  }
  if (last_step_ns_ >= 0 && now_ns - last_step_ns_ > cfg_.peer_timeout_ns) {
    // Stalled for longer than the peer waits: it may command now. Frames queued during the
    // stall can be stale or lost (a full socket queue drops the newest), so only a state heard
    // from now on counts. A peer that stays silent for its timeout is not there: claim then.
    counters_.stalls.increment();
    listen(now_ns, cfg_.peer_timeout_ns);
  }
  last_step_ns_ = now_ns;
  const auto heard_on = [&](const Slot<PeerState>& s) {
    return s.ever() && now_ns - s.received_ns <= cfg_.peer_timeout_ns &&
           (role_ != RedundancyRole::kListening || s.received_ns >= listen_since_ns_);
  };
  // Either path: the newer state is the peer's present one (the same frames go on both).
  const bool second = peer_via_sensor != nullptr && heard_on(*peer_via_sensor);
  const Slot<PeerState>& newest =
      second && (!heard_on(peer) || peer_via_sensor->received_ns > peer.received_ns)
          ? *peer_via_sensor
          : peer;
  const bool heard = heard_on(peer) || second;
  if (peer_alive_ && !heard) {
    counters_.peer_lost.increment();
  }
  peer_alive_ = heard;
  // The peer's verified commands: it is there and commands, even when its state does not
  // reach this instance (heard since listening began, as its state must be).
  const bool commands_heard =
      peer_command_ns >= 0 && now_ns - peer_command_ns <= cfg_.peer_timeout_ns &&
      (role_ != RedundancyRole::kListening || peer_command_ns >= listen_since_ns_);
  peer_state_unheard_ = commands_heard && !heard;
  if (peer_state_unheard_) {
    counters_.commands_without_state.increment();
  }
  const bool able = self != RedundancyHealth::kUnable;
  peer_ = newest.value;
  const PeerState& p = peer_;
  const bool peer_active = heard && p.role == RedundancyRole::kActive;
  peer_missing_ = !heard || p.health == RedundancyHealth::kUnable;
  peer_worse_ = peer_missing_ || p.health < self;
  // A standby peer could hold the ship better than this one does now (the handover below; not
  // a listening one: it would not claim before its window is over).
  if (heard && p.role == RedundancyRole::kStandby && p.health > self) {
    if (outranked_since_ns_ < 0) {
      outranked_since_ns_ = now_ns;
    }
  } else {
    outranked_since_ns_ = -1;
  }
  // Which of two instances that see each other commands: the healthier one; A when both are
  // equally healthy. Decided on what both published in the previous cycle (this instance's own
  // state as sent, the peer's as received), so both come to the same answer in the same cycle:
  // exactly one claims. Only with the peer's state of the previous cycle (a frame lost: wait).
  const bool peer_current = heard && now_ns - newest.received_ns <= period_ns_ + period_ns_ / 2;
  const bool lead =
      published_health_ != p.health ? published_health_ > p.health : cfg_.instance == 0U;
  // Unable to hold the ship (no estimate, no drive heard: a deaf control bus): claim nothing.
  // A claim on silence waits until this instance has been able for a peer timeout (A) or two
  // (B): a peer that is there is heard by then (a deaf one that hears again finds the peer that
  // took over), and two that become able in one cycle, deaf to each other's state, do not both
  // claim: B hears A's commands first.
  if (!able) {
    able_since_ns_ = -1;
  } else if (able_since_ns_ < 0) {
    able_since_ns_ = now_ns;
  }
  // This instance heard no drive for 2 periods (every drive sends its feedback each period): its
  // receive path failed, and every peer is silent to it; or the bus is cut and it kept no drive
  // (the panel's frames alone are no bus to command on).
  const bool deaf = bus_heard_ns < 0 || now_ns - bus_heard_ns > 2 * period_ns_;
  auto may_claim = [&](bool on_silence) {
    if (!able) {
      counters_.unable_waits.increment();
      return false;
    }
    if (deaf) {
      // Everyone is silent to a node that hears nothing, and its commands would reach no drive
      // it can see: not even a peer that yielded to it makes it claim.
      counters_.deaf_waits.increment();
      return false;
    }
    if (!on_silence) {
      return true;
    }
    if (drives_cut_with_peer) {
      counters_.split_waits.increment();  // the bus is cut: the peer commands the far side
      return false;
    }
    return now_ns - able_since_ns_ >= cfg_.peer_timeout_ns * (1 + TimeNs{cfg_.instance});
  };
  // The peer's state comes by the second path alone (its control frames silent for 2
  // periods): whatever it is, its commands reach no drive this instance hears. Not active (it
  // yielded, cut off from the drives), it leaves them to this one even when it would lead.
  const TimeNs peer_control_ns = std::max(peer.received_ns, peer_command_ns);
  const bool control_cut =
      second && (peer_control_ns < 0 || now_ns - peer_control_ns > 2 * period_ns_);
  switch (role_) {
    case RedundancyRole::kListening:
      if (peer_active || commands_heard) {
        peer_seen_active_ = true;
        become(RedundancyRole::kStandby, now_ns);
      } else if (now_ns - listen_since_ns_ >= listen_window_ns_) {
        // A peer that is there but not active: standby, and the rule below decides.
        if (heard) {
          become(RedundancyRole::kStandby, now_ns);
        } else if (may_claim(true)) {
          become(RedundancyRole::kActive, now_ns);
        }
      }
      break;
    case RedundancyRole::kStandby:
      peer_seen_active_ = peer_seen_active_ || peer_active || commands_heard;
      // Silent for its timeout (killed, hung, cut off; neither its state nor its commands
      // heard): take over. Heard but not active (it yielded, or it restarted and listens):
      // claim if this one is the one to command.
      if ((!heard && !commands_heard && may_claim(true)) ||
          (!peer_active && peer_current && (lead || control_cut) && may_claim(false))) {
        become(RedundancyRole::kActive, now_ns);
      }
      break;
    case RedundancyRole::kActive:
      // Neither a drive nor the peer heard for 2 periods (a cut that left this one with the
      // panel alone): its commands reach no drive it can see, and the peer, on the drives'
      // side, claims after its peer timeout. Yield before that, so both never command.
      // Only a peer that fell silent with the drives (within 2 periods of the last one heard):
      // a short gap in the drives' frames after the peer died long ago is no cut.
      const TimeNs quiet_ns = 2 * period_ns_;
      const TimeNs peer_last_ns = std::max(peer.received_ns, peer_command_ns);
      const bool peer_fell_quiet = peer_last_ns >= 0 && now_ns - peer_last_ns > quiet_ns &&
                                   bus_heard_ns >= 0 && peer_last_ns >= bus_heard_ns - quiet_ns;
      if (deaf && peer_fell_quiet && able) {
        counters_.cut_off_yields.increment();
        become(RedundancyRole::kStandby, now_ns);
        break;
      }
      if (!able && deaf) {
        // Its control bus receive path failed (DpNode: nothing received for 0.3 s is its
        // control bus down, so unable): it cannot hear a peer or a drive, and its commands go
        // out blind. Yield at once, so the peer takes over from commands still close to its
        // own. An instance unable for another reason keeps the drives and the panel until a
        // healthier standby is heard (the rule below).
        counters_.unable_yields.increment();
        become(RedundancyRole::kStandby, now_ns);
        break;
      }
      if (!heard && commands_heard && cfg_.instance == 1U) {
        // Both command and neither hears the other's state (both claimed at one start, each
        // deaf to the other's state): B gives way, A keeps the drives.
        counters_.both_active.increment();
        become(RedundancyRole::kStandby, now_ns);
      } else if (peer_active) {
        counters_.both_active.increment();
        if (!lead) {
          become(RedundancyRole::kStandby, now_ns);
        }
      } else if (outranked_since_ns_ >= 0 &&
                 now_ns - outranked_since_ns_ >= kFaultHoldPeriods * period_ns_) {
        // Less healthy than the standby for a few cycles (not one bad step): hand over. Equal
        // health keeps the active one (no handing back and forth).
        become(RedundancyRole::kStandby, now_ns);
      }
      break;
  }
  published_health_ = self;
  return role_;
}

}  // namespace dp::app
