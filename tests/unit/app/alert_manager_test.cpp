// The alert manager's state machine (IEC 62923-1): latch until acknowledged, rectified while
// unacknowledged, cautions without acknowledgement, one alert per unit, the change ring and
// the round-robin repetition.
#include "firmware/app/alert_manager.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace dp::app {
namespace {

constexpr auto bit_of(Alarm a) {
  return static_cast<std::uint8_t>(a);
}

struct Feed {
  AlertManager m;
  AlarmMask alarms{0U};
  std::array<std::uint32_t, kAlarmCount> units{};
  TimeNs now{0};
  void set(Alarm a, bool on) { alarms = on ? (alarms | alarm_bit(a)) : (alarms & ~alarm_bit(a)); }
  void set_unit(Alarm a, std::size_t k, bool on) {
    std::uint32_t& u = units[static_cast<std::size_t>(a)];
    u = on ? (u | (1U << k)) : (u & ~(1U << k));
    set(a, u != 0U);
  }
  void step() {
    now += 100 * kNsPerMs;
    m.update(alarms, units, now);
  }
  AlertState state(Alarm a, std::size_t unit = 0U) const { return m.record(a, unit)->state; }
  std::vector<AlertChange> changes(std::uint32_t& cursor) const {
    std::array<AlertChange, 16> buf{};
    std::uint32_t lost = 0U;
    const std::size_t n = m.read_changes(cursor, buf, lost);
    return {buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n)};
  }
};

TEST(AlertManager, TableHoldsEveryAlarmAndUnit) {
  // 5 alarms of units (3 + 3 references/gyros... see alert_unit_capacity) and one per other alarm.
  std::size_t n = 0U;
  for (std::size_t b = 0U; b < kAlarmCount; ++b) {
    const auto a = static_cast<Alarm>(b);
    EXPECT_EQ(alert_unit_capacity(a) > 1U, alarm_unit_kind(a) != nullptr) << alarm_name(a);
    for (std::size_t k = 0U; k < alert_unit_capacity(a); ++k) {
      EXPECT_EQ(alert_index(b, k), n) << alarm_name(a) << " unit " << k;
      ++n;
    }
    EXPECT_EQ(alert_index(b, alert_unit_capacity(a)),
              alarm_unit_kind(a) == nullptr ? alert_index(b, 0U) : kAlertInstances);
  }
  EXPECT_EQ(n, kAlertInstances);
  EXPECT_EQ(alert_index(kAlarmCount, 0U), kAlertInstances);
}

TEST(AlertManager, StartUpConditionsAreNotAlertsUnlessTheyOutlastTheWindow) {
  Feed f;
  f.m.reset(1 * kNsPerS);
  f.set_unit(Alarm::kThrusterFeedbackLost, 0U, true);  // clears inside the window
  f.set_unit(Alarm::kThrusterFeedbackLost, 1U, true);  // outlasts it
  for (int i = 0; i < 5; ++i) {
    f.step();
  }
  f.set_unit(Alarm::kThrusterFeedbackLost, 0U, false);
  for (int i = 0; i < 5; ++i) {
    f.step();  // to 1.0 s; the first update was at 0.1 s: the window ends at 1.1 s
  }
  EXPECT_EQ(f.m.standing(), 0U);
  EXPECT_EQ(f.m.counters().startup_inhibited.value(), 2U);
  f.step();  // 1.1 s
  EXPECT_EQ(f.state(Alarm::kThrusterFeedbackLost, 0U), AlertState::kNormal);
  EXPECT_EQ(f.state(Alarm::kThrusterFeedbackLost, 1U), AlertState::kActiveUnacknowledged);
  EXPECT_EQ(f.m.record(Alarm::kThrusterFeedbackLost, 1U)->raised_ns, 1100 * kNsPerMs);
  EXPECT_EQ(f.m.standing(), 1U);
  EXPECT_EQ(f.m.counters().raises.value(), 1U);
}

TEST(AlertManager, OneFaultOneAlert) {
  Feed f;
  // Every position reference lost in one cycle: one alert, dead reckoning; the references'
  // losses are part of it.
  f.set_unit(Alarm::kPositionRefLost, 0U, true);
  f.set_unit(Alarm::kPositionRefLost, 1U, true);
  f.set(Alarm::kDeadReckoning, true);
  f.step();
  EXPECT_EQ(f.state(Alarm::kDeadReckoning), AlertState::kActiveUnacknowledged);
  EXPECT_EQ(f.state(Alarm::kPositionRefLost, 0U), AlertState::kNormal);
  EXPECT_EQ(f.state(Alarm::kPositionRefLost, 1U), AlertState::kNormal);
  EXPECT_EQ(f.m.counters().raises.value(), 1U);
  EXPECT_EQ(f.m.counters().aggregated.value(), 2U);
  f.step();
  EXPECT_EQ(f.m.counters().aggregated.value(), 2U);  // counted once per rise
  // Reference 0 comes back, reference 1 stays lost: the cause has gone, its consequence that
  // remains is an alert of its own now.
  f.set_unit(Alarm::kPositionRefLost, 0U, false);
  f.set(Alarm::kDeadReckoning, false);
  f.set_unit(Alarm::kPositionRefLost, 1U, true);
  f.step();
  EXPECT_EQ(f.state(Alarm::kDeadReckoning), AlertState::kRectifiedUnacknowledged);
  EXPECT_EQ(f.state(Alarm::kPositionRefLost, 0U), AlertState::kNormal);
  EXPECT_EQ(f.state(Alarm::kPositionRefLost, 1U), AlertState::kActiveUnacknowledged);
  // An alert raised before its cause stays (two faults, two alerts): thruster 2's feedback lost,
  // then the control bus goes down and every feedback times out.
  Feed g;
  g.set_unit(Alarm::kThrusterFeedbackLost, 2U, true);
  g.step();
  for (std::size_t k = 0U; k < 7U; ++k) {
    g.set_unit(Alarm::kThrusterFeedbackLost, k, true);
  }
  g.set(Alarm::kControlBusDown, true);
  g.step();
  EXPECT_EQ(g.state(Alarm::kThrusterFeedbackLost, 2U), AlertState::kActiveUnacknowledged);
  EXPECT_EQ(g.state(Alarm::kThrusterFeedbackLost, 0U), AlertState::kNormal);
  EXPECT_EQ(g.state(Alarm::kControlBusDown), AlertState::kActiveUnacknowledged);
  EXPECT_EQ(g.m.counters().raises.value(), 2U);
  EXPECT_EQ(g.m.counters().aggregated.value(), 6U);
}

// A bus that loses frames (issue 13): the sensors and thrusters that lose a few frames in a row
// while it does are part of its alert, the other bus's units are not; the loss itself is part
// of its bus's down alert.
TEST(AlertManager, ABusLosingFramesIsTheCauseOfTheTimeoutsBehindIt) {
  Feed f;
  f.set(Alarm::kSensorBusFrameLoss, true);
  f.step();
  f.set(Alarm::kWindLost, true);
  f.set_unit(Alarm::kHeadingRefRejected, 1U, true);
  f.set_unit(Alarm::kThrusterFeedbackLost, 3U, true);  // the control bus: not its consequence
  f.step();
  EXPECT_EQ(f.state(Alarm::kSensorBusFrameLoss), AlertState::kActiveUnacknowledged);
  EXPECT_EQ(f.state(Alarm::kWindLost), AlertState::kNormal);
  EXPECT_EQ(f.state(Alarm::kHeadingRefRejected, 1U), AlertState::kNormal);
  EXPECT_EQ(f.state(Alarm::kThrusterFeedbackLost, 3U), AlertState::kActiveUnacknowledged);
  EXPECT_EQ(f.m.counters().raises.value(), 2U);
  Feed g;
  g.set(Alarm::kControlBusFrameLoss, true);
  g.set(Alarm::kOperatorHeartbeatLost, true);
  g.set_unit(Alarm::kThrusterFeedbackLost, 0U, true);
  g.step();
  EXPECT_EQ(g.m.counters().raises.value(), 1U);
  EXPECT_EQ(g.state(Alarm::kControlBusFrameLoss), AlertState::kActiveUnacknowledged);
  Feed h;
  h.set(Alarm::kSensorBusDown, true);
  h.set(Alarm::kSensorBusFrameLoss, true);  // the frames lost across the outage
  h.step();
  EXPECT_EQ(h.m.counters().raises.value(), 1U);
  EXPECT_EQ(h.state(Alarm::kSensorBusFrameLoss), AlertState::kNormal);
}

// The cause hold: consequences that clear within it after their cause cleared are no alerts;
// one that outlasts it raises then.
TEST(AlertManager, ACauseHoldsForItsHoldTimeAfterItCleared) {
  Feed f;
  f.m.reset(0, 2 * kNsPerS);
  f.set(Alarm::kSensorBusDown, true);
  f.set(Alarm::kWindLost, true);
  f.set(Alarm::kAttitudeLost, true);
  f.step();
  EXPECT_EQ(f.m.counters().raises.value(), 1U);  // the bus only
  // The bus is back; the wind comes at once, the attitude 1.5 s later (inside the hold), the
  // rate of turn is lost 0.5 s after the bus came back (a consequence inside the hold too) and
  // comes back only after 3 s.
  f.set(Alarm::kSensorBusDown, false);
  f.set(Alarm::kWindLost, false);
  f.step();  // 0.2 s
  f.set(Alarm::kRateOfTurnLost, true);
  for (int i = 0; i < 14; ++i) {
    f.step();  // to 1.6 s
  }
  f.set(Alarm::kAttitudeLost, false);
  f.step();  // 1.7 s
  EXPECT_EQ(f.state(Alarm::kAttitudeLost), AlertState::kNormal);
  EXPECT_EQ(f.state(Alarm::kWindLost), AlertState::kNormal);
  EXPECT_EQ(f.state(Alarm::kRateOfTurnLost), AlertState::kNormal);
  EXPECT_EQ(f.m.counters().raises.value(), 1U);
  f.step();  // 1.8 s: the bus was last on at 0.1 s, so the hold lasts to 2.1 s
  f.step();
  f.step();  // 2.0 s
  EXPECT_EQ(f.state(Alarm::kRateOfTurnLost), AlertState::kNormal);
  f.step();  // 2.1 s: the hold is over, the rate of turn is still lost: its own alert now
  EXPECT_EQ(f.state(Alarm::kRateOfTurnLost), AlertState::kActiveUnacknowledged);
  EXPECT_EQ(f.m.counters().raises.value(), 2U);
  EXPECT_EQ(f.m.counters().aggregated.value(), 3U);  // wind, attitude, rate of turn
  // Without a hold (the default) a consequence left when the cause clears raises at once.
  Feed g;
  g.set(Alarm::kControlBusDown, true);
  g.set(Alarm::kNoThrusterAvailable, true);
  g.set(Alarm::kOperatorHeartbeatLost, true);
  g.step();
  EXPECT_EQ(g.m.counters().raises.value(), 1U);  // both are the control bus's consequences
  g.set(Alarm::kControlBusDown, false);
  g.step();
  EXPECT_EQ(g.state(Alarm::kNoThrusterAvailable), AlertState::kActiveUnacknowledged);
  EXPECT_EQ(g.state(Alarm::kOperatorHeartbeatLost), AlertState::kActiveUnacknowledged);
}

TEST(AlertManager, AlarmLatchesUntilAcknowledgedAndClears) {
  Feed f;
  std::uint32_t cursor = 0U;
  f.set_unit(Alarm::kThrusterFault, 3U, true);
  f.step();
  EXPECT_EQ(f.state(Alarm::kThrusterFault, 3U), AlertState::kActiveUnacknowledged);
  EXPECT_EQ(f.state(Alarm::kThrusterFault, 2U), AlertState::kNormal);
  EXPECT_TRUE(f.m.unacknowledged(AlertPriority::kAlarm));
  EXPECT_FALSE(f.m.unacknowledged(AlertPriority::kWarning));
  EXPECT_EQ(f.m.standing(), 1U);
  auto c = f.changes(cursor);
  ASSERT_EQ(c.size(), 1U);
  EXPECT_EQ(c[0].sequence, 1U);
  EXPECT_EQ(c[0].alarm, Alarm::kThrusterFault);
  EXPECT_EQ(c[0].unit, 3U);
  EXPECT_EQ(c[0].priority, AlertPriority::kAlarm);
  EXPECT_EQ(c[0].state, AlertState::kActiveUnacknowledged);
  // Held for a while: no more changes.
  for (int i = 0; i < 50; ++i) {
    f.step();
  }
  EXPECT_TRUE(f.changes(cursor).empty());
  // Acknowledged while active, then cleared: normal.
  EXPECT_EQ(f.m.acknowledge(bit_of(Alarm::kThrusterFault), 3U, f.now), 1U);
  EXPECT_EQ(f.state(Alarm::kThrusterFault, 3U), AlertState::kActiveAcknowledged);
  EXPECT_FALSE(f.m.unacknowledged(AlertPriority::kAlarm));
  f.set_unit(Alarm::kThrusterFault, 3U, false);
  f.step();
  EXPECT_EQ(f.state(Alarm::kThrusterFault, 3U), AlertState::kNormal);
  EXPECT_EQ(f.m.standing(), 0U);
  c = f.changes(cursor);
  ASSERT_EQ(c.size(), 2U);
  EXPECT_EQ(c[0].state, AlertState::kActiveAcknowledged);
  EXPECT_EQ(c[1].state, AlertState::kNormal);
  EXPECT_EQ(f.m.counters().raises.value(), 1U);
  EXPECT_EQ(f.m.counters().acknowledged.value(), 1U);
}

TEST(AlertManager, AConditionGoneBeforeTheAcknowledgementStaysLatched) {
  Feed f;
  f.set(Alarm::kDeadReckoning, true);
  f.step();
  f.set(Alarm::kDeadReckoning, false);
  f.step();
  EXPECT_EQ(f.state(Alarm::kDeadReckoning), AlertState::kRectifiedUnacknowledged);
  EXPECT_TRUE(f.m.unacknowledged(AlertPriority::kAlarm));
  for (int i = 0; i < 100; ++i) {
    f.step();
  }
  EXPECT_EQ(f.state(Alarm::kDeadReckoning), AlertState::kRectifiedUnacknowledged);
  // Back before the acknowledgement: active-unacknowledged again, counted as a raise.
  f.set(Alarm::kDeadReckoning, true);
  f.step();
  EXPECT_EQ(f.state(Alarm::kDeadReckoning), AlertState::kActiveUnacknowledged);
  EXPECT_EQ(f.m.counters().raises.value(), 2U);
  f.set(Alarm::kDeadReckoning, false);
  f.step();
  // The acknowledgement of a rectified alert returns it to normal.
  EXPECT_EQ(f.m.acknowledge(bit_of(Alarm::kDeadReckoning), kNoAlertUnit, f.now), 1U);
  EXPECT_EQ(f.state(Alarm::kDeadReckoning), AlertState::kNormal);
  EXPECT_EQ(f.m.standing(), 0U);
  EXPECT_FALSE(f.m.unacknowledged(AlertPriority::kAlarm));
}

TEST(AlertManager, ACautionNeedsNoAcknowledgement) {
  Feed f;
  ASSERT_EQ(alarm_priority(Alarm::kSetpointRefused), AlertPriority::kCaution);
  f.set(Alarm::kSetpointRefused, true);
  f.step();
  EXPECT_EQ(f.state(Alarm::kSetpointRefused), AlertState::kActiveAcknowledged);
  EXPECT_FALSE(f.m.unacknowledged(AlertPriority::kCaution));
  f.set(Alarm::kSetpointRefused, false);
  f.step();
  EXPECT_EQ(f.state(Alarm::kSetpointRefused), AlertState::kNormal);
  EXPECT_EQ(f.m.counters().raises.value(), 1U);
}

TEST(AlertManager, AcknowledgementsCountWhatTheyFound) {
  Feed f;
  f.set_unit(Alarm::kPositionRefLost, 0U, true);
  f.set_unit(Alarm::kPositionRefLost, 2U, true);
  f.set(Alarm::kWindLost, true);
  f.step();
  ASSERT_EQ(alarm_priority(Alarm::kPositionRefLost), AlertPriority::kWarning);
  EXPECT_TRUE(f.m.unacknowledged(AlertPriority::kWarning));
  // Unit 0xFF: every unit of the alarm.
  EXPECT_EQ(f.m.acknowledge(bit_of(Alarm::kPositionRefLost), kNoAlertUnit, f.now), 2U);
  EXPECT_EQ(f.m.acknowledge(bit_of(Alarm::kPositionRefLost), 1U, f.now), 0U);
  EXPECT_EQ(f.m.counters().ack_ignored.value(), 1U);
  EXPECT_EQ(f.m.acknowledge(bit_of(Alarm::kPositionRefLost), 7U, f.now), 0U);  // no unit 7
  EXPECT_EQ(f.m.acknowledge(200U, 0U, f.now), 0U);                             // no alarm 200
  EXPECT_EQ(f.m.counters().ack_unknown.value(), 2U);
  EXPECT_EQ(f.m.acknowledge_all(f.now), 1U);  // the wind
  EXPECT_EQ(f.m.acknowledge_all(f.now), 0U);
  EXPECT_EQ(f.m.counters().acknowledged.value(), 3U);
  EXPECT_EQ(f.m.counters().ack_ignored.value(), 2U);
  EXPECT_FALSE(f.m.unacknowledged(AlertPriority::kWarning));
  EXPECT_EQ(f.m.standing(), 3U);  // still active
}

TEST(AlertManager, ARingReaderThatFallsBehindIsToldHowManyItLost) {
  Feed f;
  std::uint32_t cursor = 0U;
  // 100 raise/rectify pairs of one warning: 200 changes, the ring keeps the last 128.
  for (int i = 0; i < 100; ++i) {
    f.set(Alarm::kWindLost, true);
    f.step();
    f.set(Alarm::kWindLost, false);
    f.step();
  }
  EXPECT_EQ(f.m.latest_sequence(), 200U);
  std::array<AlertChange, 200> buf{};
  std::uint32_t lost = 0U;
  const std::size_t n = f.m.read_changes(cursor, buf, lost);
  EXPECT_EQ(lost, 200U - AlertManager::kChangeRing);
  EXPECT_EQ(n, AlertManager::kChangeRing);
  EXPECT_EQ(buf[0].sequence, lost + 1U);
  EXPECT_EQ(buf[n - 1U].sequence, 200U);
  EXPECT_EQ(cursor, 200U);
  // A small buffer reads in pieces, in order.
  Feed g;
  std::uint32_t c2 = 0U;
  for (std::size_t k = 0U; k < 8U; ++k) {
    g.set_unit(Alarm::kThrusterFeedbackLost, k, true);
  }
  g.step();
  std::array<AlertChange, 3> small{};
  std::uint32_t lost2 = 0U;
  std::vector<std::uint8_t> units;
  for (std::size_t got = g.m.read_changes(c2, small, lost2); got > 0U;
       got = g.m.read_changes(c2, small, lost2)) {
    for (std::size_t i = 0U; i < got; ++i) {
      units.push_back(small[i].unit);
    }
  }
  EXPECT_EQ(lost2, 0U);
  EXPECT_EQ(units, (std::vector<std::uint8_t>{0, 1, 2, 3, 4, 5, 6, 7}));
}

TEST(AlertManager, RepetitionVisitsEveryStandingAlertInTurn) {
  Feed f;
  std::size_t cursor = 0U;
  AlertChange c{};
  EXPECT_FALSE(f.m.next_standing(cursor, c));
  f.set_unit(Alarm::kThrusterMismatch, 1U, true);
  f.set(Alarm::kWindLost, true);
  f.set(Alarm::kConsequence, true);
  f.step();
  std::vector<Alarm> seen;
  for (int i = 0; i < 6; ++i) {
    ASSERT_TRUE(f.m.next_standing(cursor, c));
    EXPECT_EQ(c.sequence, 0U);
    seen.push_back(c.alarm);
  }
  // Three standing alerts, each twice in six turns, in table order.
  EXPECT_EQ(seen,
            (std::vector<Alarm>{Alarm::kConsequence, Alarm::kWindLost, Alarm::kThrusterMismatch,
                                Alarm::kConsequence, Alarm::kWindLost, Alarm::kThrusterMismatch}));
}

}  // namespace
}  // namespace dp::app
