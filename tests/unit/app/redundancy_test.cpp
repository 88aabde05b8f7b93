// The redundant pair's arbitration (firmware/app/redundancy.hpp): two arbiters exchange their
// states as the bus would (each sees the other's state of the previous cycle), and the tests try
// to make both active: a simultaneous start, a start in either order, a kill, a hang longer than
// the peer timeout, a healed partition, a faulty active one, flapping health, and the
// partitions of 2026-12-24 (a state that does not reach the peer while the commands do, a deaf
// control bus, two that become able in one cycle deaf to each other's state).
#include "firmware/app/redundancy.hpp"

#include <gtest/gtest.h>

#include <array>

namespace dp::app {
namespace {

constexpr TimeNs kPeriod = 100 * kNsPerMs;

struct Pair {
  std::array<RedundancyArbiter, 2> arb{};
  std::array<Slot<PeerState>, 2> seen{};  ///< seen[i]: what instance i last received
  std::array<RedundancyHealth, 2> health{RedundancyHealth::kFull, RedundancyHealth::kFull};
  std::array<bool, 2> running{true, true};  ///< false: stopped (killed or hung)
  std::array<bool, 2> link{true, true};     ///< false: i's frames do not reach the other
  /// true: i's state does not reach the other while its commands do (a filter or key fault)
  std::array<bool, 2> state_lost{false, false};
  std::array<TimeNs, 2> command_seen{-1, -1};  ///< command_seen[i]: i's last verified command
  std::array<bool, 2> deaf{false, false};      ///< true: i receives nothing on the bus
  std::array<TimeNs, 2> bus_heard{-1, -1};     ///< when i last received a frame
  /// true: drives i heard fell silent with the peer (DpNode's drives_cut_with_peer)
  std::array<bool, 2> cut{false, false};
  /// The second path (the sensor bus): i's states reach the other there too.
  std::array<bool, 2> second_path{false, false};
  std::array<bool, 2> sensor_link{true, true};   ///< false: i's states lost on the sensor bus
  std::array<Slot<PeerState>, 2> seen_sensor{};  ///< seen_sensor[i]: what i received there
  TimeNs now{0};
  int both_commanding_cycles{0};

  Pair() {
    for (std::uint8_t i = 0U; i < 2U; ++i) {
      RedundancyConfig c{};
      c.enabled = true;
      c.instance = i;
      EXPECT_EQ(arb[i].init(c, kPeriod), Status::kOk);
    }
  }
  /// One period: each running instance steps on what it has received, then "sends".
  void cycle() {
    std::array<PeerState, 2> sent{};
    std::array<bool, 2> did_send{};
    for (std::size_t i = 0U; i < 2U; ++i) {
      if (!running[i]) {
        continue;
      }
      if (!deaf[i]) {
        bus_heard[i] = now;  // the drives' feedback reaches it
      }
      sent[i].role = arb[i].step(now, seen[i], health[i], command_seen[i], bus_heard[i], cut[i],
                                 second_path[i] ? &seen_sensor[i] : nullptr);
      sent[i].health = health[i];
      did_send[i] = true;
    }
    if (did_send[0] && did_send[1] && sent[0].role == RedundancyRole::kActive &&
        sent[1].role == RedundancyRole::kActive) {
      ++both_commanding_cycles;
    }
    for (std::size_t i = 0U; i < 2U; ++i) {
      if (did_send[i] && link[i] && !state_lost[i]) {
        seen[1U - i].set(sent[i], now);
      }
      if (did_send[i] && sensor_link[i] && !state_lost[i]) {
        seen_sensor[1U - i].set(sent[i], now);
      }
      if (did_send[i] && link[i] && sent[i].role == RedundancyRole::kActive) {
        command_seen[1U - i] = now;  // the active one's commands, verified by the other
      }
    }
    now += kPeriod;
  }
  void run_s(double s) {
    for (int k = 0; k < static_cast<int>(s * 10.0 + 0.5); ++k) {
      cycle();
    }
  }
  [[nodiscard]] RedundancyRole role(std::size_t i) const { return arb[i].role(); }
  [[nodiscard]] int actives() const {
    return static_cast<int>(running[0] && role(0) == RedundancyRole::kActive) +
           static_cast<int>(running[1] && role(1) == RedundancyRole::kActive);
  }
};

TEST(Redundancy, ASingleInstanceIsAlwaysActive) {
  RedundancyArbiter a;
  ASSERT_EQ(a.init(RedundancyConfig{}, kPeriod), Status::kOk);
  EXPECT_EQ(a.step(0, Slot<PeerState>{}, RedundancyHealth::kUnable, -1, -1),
            RedundancyRole::kActive);
  EXPECT_FALSE(a.peer_missing());
}

TEST(Redundancy, ConfigOutOfRangeIsRefused) {
  RedundancyArbiter a;
  RedundancyConfig c{};
  c.enabled = true;
  c.instance = 2U;
  EXPECT_EQ(a.init(c, kPeriod), Status::kInvalidArgument);
  c.instance = 1U;
  c.peer_timeout_ns = 950 * kNsPerMs;  // leaves no period of the 1 s takeover
  EXPECT_EQ(a.init(c, kPeriod), Status::kInvalidArgument);
  c.peer_timeout_ns = 150 * kNsPerMs;  // under two periods: one late frame would be a takeover
  EXPECT_EQ(a.init(c, kPeriod), Status::kInvalidArgument);
  c.peer_timeout_ns = 500 * kNsPerMs;
  c.listen_ns = 0;
  EXPECT_EQ(a.init(c, kPeriod), Status::kInvalidArgument);
}

TEST(Redundancy, StartedTogetherExactlyAIsActive) {
  Pair p;
  p.run_s(0.5);
  EXPECT_EQ(p.actives(), 0) << "nobody commands while listening";
  p.run_s(5.0);
  EXPECT_EQ(p.role(0), RedundancyRole::kActive);
  EXPECT_EQ(p.role(1), RedundancyRole::kStandby);
  EXPECT_EQ(p.both_commanding_cycles, 0);
}

TEST(Redundancy, ALaterStarterFollowsTheActiveOne) {
  for (std::size_t first : {0U, 1U}) {
    Pair p;
    p.running[1U - first] = false;
    p.run_s(5.0);
    EXPECT_EQ(p.role(first), RedundancyRole::kActive);
    p.running[1U - first] = true;
    p.run_s(5.0);
    EXPECT_EQ(p.role(first), RedundancyRole::kActive) << "first " << first;
    EXPECT_EQ(p.role(1U - first), RedundancyRole::kStandby);
    EXPECT_EQ(p.both_commanding_cycles, 0);
    EXPECT_EQ(p.arb[1U - first].counters().claims.value(), 0U);
  }
}

TEST(Redundancy, TheStandbyTakesOverWithinOneSecondOfAKill) {
  Pair p;
  p.run_s(5.0);
  ASSERT_EQ(p.role(0), RedundancyRole::kActive);
  p.running[0] = false;  // SIGKILL
  const TimeNs killed = p.now;
  while (p.role(1) != RedundancyRole::kActive && p.now - killed < 3 * kNsPerS) {
    p.cycle();
  }
  EXPECT_EQ(p.role(1), RedundancyRole::kActive);
  EXPECT_LE(p.arb[1].takeover_ns() - killed, 1 * kNsPerS);
  EXPECT_EQ(p.arb[1].counters().takeovers.value(), 1U);
  EXPECT_TRUE(p.arb[1].peer_missing());
  // A restarted A listens, follows B and does not take the drives back.
  p.arb[0] = RedundancyArbiter{};
  RedundancyConfig c{};
  c.enabled = true;
  ASSERT_EQ(p.arb[0].init(c, kPeriod), Status::kOk);
  p.seen[0] = Slot<PeerState>{};
  p.running[0] = true;
  p.run_s(10.0);
  EXPECT_EQ(p.role(0), RedundancyRole::kStandby);
  EXPECT_EQ(p.role(1), RedundancyRole::kActive);
  EXPECT_FALSE(p.arb[1].peer_missing());
  EXPECT_EQ(p.both_commanding_cycles, 0);
}

TEST(Redundancy, AHungActiveOneComesBackAsStandbyWithoutCommanding) {
  for (double hang_s : {0.3, 0.7, 3.0, 30.0}) {
    Pair p;
    p.run_s(5.0);
    p.running[0] = false;  // SIGSTOP: its state (and its frames) freeze
    p.run_s(hang_s);
    p.running[0] = true;  // SIGCONT: its first cycle sees the gap
    p.run_s(5.0);
    EXPECT_EQ(p.both_commanding_cycles, 0) << hang_s;
    EXPECT_EQ(p.actives(), 1) << hang_s;
    if (hang_s < 0.5) {
      EXPECT_EQ(p.role(0), RedundancyRole::kActive) << "a short hang is no takeover";
      EXPECT_EQ(p.arb[1].counters().takeovers.value(), 0U);
    } else {
      EXPECT_EQ(p.role(1), RedundancyRole::kActive) << hang_s;
      EXPECT_EQ(p.role(0), RedundancyRole::kStandby) << hang_s;
      EXPECT_EQ(p.arb[0].counters().stalls.value(), 1U);
    }
  }
}

TEST(Redundancy, AHealedPartitionLeavesOneActive) {
  Pair p;
  p.run_s(5.0);
  p.link = {false, false};  // neither hears the other: both take the drives (the drives are
  p.run_s(3.0);             // on one side of a real partition; here both sides)
  EXPECT_EQ(p.actives(), 2);
  p.link = {true, true};
  p.run_s(0.3);
  EXPECT_EQ(p.actives(), 1);
  EXPECT_EQ(p.role(0), RedundancyRole::kActive);
  EXPECT_EQ(p.arb[1].counters().yields.value(), 1U);
}

TEST(Redundancy, AStandbyThatHearsOnlyTheActiveOnesCommandsClaimsNothing) {
  Pair p;
  p.run_s(5.0);
  ASSERT_EQ(p.role(0), RedundancyRole::kActive);
  p.state_lost[0] = true;  // A's state no longer reaches B; its commands do
  p.run_s(30.0);
  EXPECT_EQ(p.both_commanding_cycles, 0);
  EXPECT_EQ(p.role(0), RedundancyRole::kActive);
  EXPECT_EQ(p.role(1), RedundancyRole::kStandby);
  EXPECT_TRUE(p.arb[1].peer_state_unheard());
  EXPECT_GE(p.arb[1].counters().commands_without_state.value(), 290U);
  // A dies: its commands stop too, and B takes over within the peer timeout and a period.
  p.running[0] = false;
  p.run_s(0.5);
  EXPECT_EQ(p.role(1), RedundancyRole::kActive);
  EXPECT_EQ(p.arb[1].counters().takeovers.value(), 1U);
  EXPECT_FALSE(p.arb[1].peer_state_unheard());
}

TEST(Redundancy, AnUnableInstanceClaimsNothing) {
  Pair p;
  p.health = {RedundancyHealth::kUnable, RedundancyHealth::kUnable};  // no estimate yet
  p.run_s(5.0);
  EXPECT_EQ(p.actives(), 0);
  EXPECT_GT(p.arb[0].counters().unable_waits.value(), 0U);
  p.health = {RedundancyHealth::kFull, RedundancyHealth::kFull};
  p.run_s(1.0);
  EXPECT_EQ(p.actives(), 1);
  EXPECT_EQ(p.role(0), RedundancyRole::kActive);
  // The active one dies while the standby cannot hold the ship: the standby waits.
  p.health[1] = RedundancyHealth::kUnable;
  p.running[0] = false;
  p.run_s(3.0);
  EXPECT_EQ(p.actives(), 0);
  // Able again: B claims on silence two peer timeouts after it became able (A: one), so two
  // that become able together do not both claim.
  p.health[1] = RedundancyHealth::kDegraded;
  p.run_s(0.7);
  EXPECT_EQ(p.role(1), RedundancyRole::kStandby);
  p.run_s(0.2);
  EXPECT_EQ(p.role(1), RedundancyRole::kActive);
  EXPECT_EQ(p.both_commanding_cycles, 0);
}

TEST(Redundancy, ADeafActiveOneYieldsAndTheStandbyTakesOver) {
  Pair p;
  p.run_s(5.0);
  ASSERT_EQ(p.role(0), RedundancyRole::kActive);
  // A's control bus receive path fails: it hears neither B nor a drive; B hears A. DpNode
  // finds its control bus down after 0.3 s (nothing received), so it is unable from then on.
  p.link[1] = false;
  p.deaf[0] = true;
  p.run_s(0.3);
  // Neither a drive nor B heard for 2 periods: it yields while still able (2026-12-25; before,
  // when it became unable).
  EXPECT_EQ(p.role(0), RedundancyRole::kStandby);
  EXPECT_EQ(p.arb[0].counters().cut_off_yields.value(), 1U);
  EXPECT_EQ(p.role(1), RedundancyRole::kStandby);  // A is there and leads: B waits
  p.health[0] = RedundancyHealth::kUnable;
  p.run_s(0.1);
  EXPECT_EQ(p.arb[0].counters().unable_yields.value(), 0U);
  p.run_s(0.1);
  EXPECT_EQ(p.role(1), RedundancyRole::kActive);  // it heard A yield: break before make
  p.run_s(30.0);
  EXPECT_EQ(p.both_commanding_cycles, 0);
  EXPECT_EQ(p.role(0), RedundancyRole::kStandby);  // deaf and unable: claims nothing
  // Healed: A hears B active again and stays the standby.
  p.link[1] = true;
  p.deaf[0] = false;
  p.health[0] = RedundancyHealth::kFull;
  p.run_s(10.0);
  EXPECT_EQ(p.role(0), RedundancyRole::kStandby);
  EXPECT_EQ(p.role(1), RedundancyRole::kActive);
  EXPECT_EQ(p.both_commanding_cycles, 0);
}

TEST(Redundancy, ACutBusLeavesTheActiveOneCommandingItsSide) {
  Pair p;
  p.run_s(5.0);
  ASSERT_EQ(p.role(0), RedundancyRole::kActive);
  // The control bus cut in two: neither hears the other, each still hears its side's drives,
  // and each finds drives it heard silent together with the peer.
  p.link = {false, false};
  p.cut = {true, true};
  p.run_s(30.0);
  EXPECT_EQ(p.both_commanding_cycles, 0);
  EXPECT_EQ(p.role(0), RedundancyRole::kActive);
  EXPECT_EQ(p.role(1), RedundancyRole::kStandby);
  EXPECT_GT(p.arb[1].counters().split_waits.value(), 0U);
  EXPECT_EQ(p.arb[1].counters().claims.value() + p.arb[1].counters().takeovers.value(), 0U);
  // Without the cut's evidence (the same silence, no drive lost with the peer) B claims: the
  // partition that made both command before 2026-12-25.
  Pair q;
  q.run_s(5.0);
  q.link = {false, false};
  q.run_s(30.0);
  EXPECT_GT(q.both_commanding_cycles, 0);
}

TEST(Redundancy, APeerHeardOnTheSecondPathIsThereThoughTheControlBusIsCut) {
  Pair p;
  p.second_path = {true, true};
  p.run_s(5.0);
  ASSERT_EQ(p.role(0), RedundancyRole::kActive);
  // The control bus cut between the two, no drive's evidence needed (DpNode's cut flag off):
  // each still hears the other's state on the sensor bus.
  p.link = {false, false};
  p.run_s(30.0);
  EXPECT_EQ(p.both_commanding_cycles, 0);
  EXPECT_EQ(p.role(0), RedundancyRole::kActive);
  EXPECT_EQ(p.role(1), RedundancyRole::kStandby);
  EXPECT_TRUE(p.arb[1].peer_alive());
  EXPECT_EQ(p.arb[1].counters().claims.value() + p.arb[1].counters().takeovers.value(), 0U);
  // Silent on both paths: gone, B takes over within 1 s.
  p.running[0] = false;
  p.run_s(1.0);
  EXPECT_EQ(p.role(1), RedundancyRole::kActive);
}

TEST(Redundancy, AYieldedPeerHeardOnTheSecondPathAloneLeavesTheDrivesToThisOne) {
  Pair p;
  p.second_path = {true, true};
  p.run_s(5.0);
  ASSERT_EQ(p.role(0), RedundancyRole::kActive);
  // The cut leaves A with the panel alone: A yields after 2 periods; B, which hears A's state
  // only on the sensor bus, claims although A would lead (equal health): A's commands reach
  // none of B's drives. Without the second path B waited for its peer timeout (0.4 s).
  p.link = {false, false};
  p.deaf[0] = true;
  p.run_s(0.3);
  EXPECT_EQ(p.role(0), RedundancyRole::kStandby);
  p.run_s(0.1);
  EXPECT_EQ(p.role(1), RedundancyRole::kActive);
  EXPECT_EQ(p.both_commanding_cycles, 0);
  // A, deaf, claims nothing while it would lead: no drive hears it.
  p.run_s(5.0);
  EXPECT_EQ(p.role(0), RedundancyRole::kStandby);
  EXPECT_GT(p.arb[0].counters().deaf_waits.value(), 0U);
  EXPECT_EQ(p.both_commanding_cycles, 0);
}

TEST(Redundancy, AnActiveOneThatHearsNeitherADriveNorThePeerYieldsWhileAble) {
  Pair p;
  p.run_s(5.0);
  ASSERT_EQ(p.role(0), RedundancyRole::kActive);
  // A cut leaves A with the panel alone, B with the drives: A still able for the drives' E2E
  // timeout, B claims after its peer timeout (0.4 s); A yields after 2 periods, before that.
  p.link = {false, false};
  p.deaf[0] = true;
  p.run_s(0.3);
  EXPECT_EQ(p.role(0), RedundancyRole::kStandby);
  EXPECT_EQ(p.arb[0].counters().cut_off_yields.value(), 1U);
  p.run_s(1.0);
  EXPECT_EQ(p.role(1), RedundancyRole::kActive);
  EXPECT_EQ(p.both_commanding_cycles, 0);
}

TEST(Redundancy, AGapInTheDrivesFramesLongAfterThePeerDiedIsNoCut) {
  Pair p;
  p.run_s(5.0);
  p.running[1] = false;  // B killed
  p.run_s(5.0);
  p.deaf[0] = true;  // then the drives' frames stop reaching A for 0.3 s
  p.run_s(0.3);
  EXPECT_EQ(p.role(0), RedundancyRole::kActive);
  EXPECT_EQ(p.arb[0].counters().cut_off_yields.value(), 0U);
}

TEST(Redundancy, AnActiveOneUnableButNotDeafKeepsTheDrivesWithoutAHealthierStandby) {
  Pair p;
  p.run_s(5.0);
  p.running[1] = false;  // B dies, then A loses its estimate: nobody could do better
  p.run_s(1.0);
  p.health[0] = RedundancyHealth::kUnable;
  p.run_s(5.0);
  EXPECT_EQ(p.role(0), RedundancyRole::kActive);
  EXPECT_EQ(p.arb[0].counters().unable_yields.value(), 0U);
}

TEST(Redundancy, ADeafStandbyClaimsNothingEvenBeforeItKnowsItIsUnable) {
  Pair p;
  p.run_s(5.0);
  ASSERT_EQ(p.role(0), RedundancyRole::kActive);
  // B's receive path fails: A and the drives fall silent to it at once, while its health
  // (the drives' E2E timeout, 0.5 s) is still full for longer than the peer timeout (0.4 s).
  p.link[0] = false;
  p.deaf[1] = true;
  p.run_s(0.6);
  p.health[1] = RedundancyHealth::kUnable;
  p.run_s(30.0);
  EXPECT_EQ(p.both_commanding_cycles, 0);
  EXPECT_EQ(p.role(1), RedundancyRole::kStandby);
  EXPECT_GT(p.arb[1].counters().deaf_waits.value(), 0U);
  EXPECT_EQ(p.arb[1].counters().claims.value() + p.arb[1].counters().takeovers.value(), 0U);
}

TEST(Redundancy, TwoThatBecomeAbleTogetherDeafToEachOthersStateDoNotBothClaim) {
  Pair p;
  p.state_lost = {true, true};
  p.health = {RedundancyHealth::kUnable, RedundancyHealth::kUnable};
  p.run_s(3.0);  // both windows over, both unable
  p.health = {RedundancyHealth::kFull, RedundancyHealth::kFull};
  p.run_s(30.0);
  EXPECT_EQ(p.both_commanding_cycles, 0);
  EXPECT_EQ(p.role(0), RedundancyRole::kActive);
  EXPECT_EQ(p.role(1), RedundancyRole::kStandby);
  EXPECT_EQ(p.arb[1].counters().claims.value(), 0U);
}

TEST(Redundancy, AFaultyActiveOneHandsOverBreakBeforeMake) {
  Pair p;
  p.run_s(5.0);
  p.health[0] = RedundancyHealth::kUnable;
  const TimeNs t0 = p.now;
  p.run_s(1.0);
  EXPECT_EQ(p.role(1), RedundancyRole::kActive);
  EXPECT_EQ(p.role(0), RedundancyRole::kStandby);
  EXPECT_LE(p.arb[1].takeover_ns() - t0, 1 * kNsPerS);
  EXPECT_EQ(p.both_commanding_cycles, 0);
  // A recovers: B keeps the drives (no flapping back).
  p.health[0] = RedundancyHealth::kFull;
  p.run_s(5.0);
  EXPECT_EQ(p.role(1), RedundancyRole::kActive);
  EXPECT_EQ(p.arb[0].counters().takeovers.value(), 0U);
  // Both faulty: the active one keeps commanding (nobody better to hand over to).
  p.health = {RedundancyHealth::kUnable, RedundancyHealth::kUnable};
  p.run_s(5.0);
  EXPECT_EQ(p.actives(), 1);
  EXPECT_EQ(p.role(1), RedundancyRole::kActive);
}

TEST(Redundancy, FlappingHealthNeverMakesBothActive) {
  Pair p;
  p.run_s(3.0);
  for (int k = 0; k < 400; ++k) {
    p.health[0] = static_cast<RedundancyHealth>(k % 3);
    p.health[1] = static_cast<RedundancyHealth>((k % 5) < 3 ? 2 : k % 2);
    p.link[0] = (k % 17) != 0;  // a frame lost now and then
    p.cycle();
  }
  EXPECT_EQ(p.both_commanding_cycles, 0);
  EXPECT_EQ(p.actives(), 1);
}

// Issue 13: the active one loses its own references (its sensor bus interface: dead reckoning)
// while the standby has them: the healthier standby takes over; a fault both see alike moves
// nothing; a degraded standby is "worse" (the active one's alert), not missing.
TEST(Redundancy, ADegradedActiveOneHandsOverToAFullStandby) {
  Pair p;
  p.run_s(5.0);
  ASSERT_EQ(p.role(0), RedundancyRole::kActive);
  EXPECT_FALSE(p.arb[0].peer_worse());
  p.health = {RedundancyHealth::kDegraded,
              RedundancyHealth::kDegraded};  // every GNSS lost, for both
  p.run_s(5.0);
  EXPECT_EQ(p.role(0), RedundancyRole::kActive);
  EXPECT_FALSE(p.arb[0].peer_worse());
  p.health = {RedundancyHealth::kFull, RedundancyHealth::kFull};
  p.run_s(1.0);
  p.health[1] = RedundancyHealth::kDegraded;  // the standby's own fault: a hidden failure, reported
                                              // by the active one
  p.run_s(1.0);
  EXPECT_EQ(p.role(0), RedundancyRole::kActive);
  EXPECT_TRUE(p.arb[0].peer_worse());
  EXPECT_FALSE(p.arb[0].peer_missing());
  p.health[1] = RedundancyHealth::kFull;
  p.run_s(1.0);
  EXPECT_FALSE(p.arb[0].peer_worse());
  p.health[0] = RedundancyHealth::kDegraded;  // the active one's own fault
  const TimeNs t0 = p.now;
  p.run_s(1.0);
  EXPECT_EQ(p.role(1), RedundancyRole::kActive);
  EXPECT_EQ(p.role(0), RedundancyRole::kStandby);
  EXPECT_LE(p.arb[1].takeover_ns() - t0, 6 * kPeriod);  // 3 cycles held, yield, claim
  EXPECT_TRUE(p.arb[1].peer_worse());
  EXPECT_EQ(p.both_commanding_cycles, 0);
  p.health[0] = RedundancyHealth::kFull;  // healed: equal health keeps B
  p.run_s(5.0);
  EXPECT_EQ(p.role(1), RedundancyRole::kActive);
  EXPECT_FALSE(p.arb[1].peer_worse());
  // An unable active one hands over to a degraded standby (better than nothing).
  p.health = {RedundancyHealth::kDegraded, RedundancyHealth::kUnable};
  p.run_s(1.0);
  EXPECT_EQ(p.role(0), RedundancyRole::kActive);
  EXPECT_EQ(p.both_commanding_cycles, 0);
}

TEST(Redundancy, AHealthierListeningPeerIsNoReasonToYield) {
  Pair p;
  p.run_s(5.0);
  ASSERT_EQ(p.role(0), RedundancyRole::kActive);
  p.health[0] = RedundancyHealth::kDegraded;
  // B restarts (a fresh arbiter listens): A must not yield to it before it can claim.
  RedundancyConfig c{};
  c.enabled = true;
  c.instance = 1U;
  ASSERT_EQ(p.arb[1].init(c, kPeriod), Status::kOk);
  int uncommanded = 0;
  for (int k = 0; k < 30; ++k) {
    const bool listening = p.role(1) == RedundancyRole::kListening;
    p.cycle();
    if (listening) {
      EXPECT_EQ(p.role(0), RedundancyRole::kActive) << "cycle " << k;
    }
    uncommanded += static_cast<int>(p.actives() == 0);
  }
  EXPECT_EQ(uncommanded, 1);  // the handover's one cycle (break before make)
  EXPECT_EQ(p.both_commanding_cycles, 0);
  EXPECT_EQ(p.role(1), RedundancyRole::kActive);  // listened, stood by, then took the drives
}

}  // namespace
}  // namespace dp::app
