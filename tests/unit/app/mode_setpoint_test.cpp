// ModeLogic and SetpointReference on their own.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/app/alarms.hpp"
#include "firmware/app/mode_logic.hpp"
#include "firmware/app/setpoint_reference.hpp"
#include "firmware/math/angles.hpp"

namespace dp::app {
namespace {

Health healthy() {
  Health h;
  h.estimate_valid = true;
  h.thrusters_configured = 7;
  h.thrusters_available = 7;
  h.operator_alive = true;
  return h;
}

TEST(ModeLogicTest, StartsInStandbyAndEngagesOnlyWhenReady) {
  ModeLogic m;
  m.init(2 * kNsPerS);
  EXPECT_EQ(m.mode(), DpMode::kStandby);
  Health h = healthy();
  h.estimate_valid = false;
  EXPECT_FALSE(m.request(ModeRequest::kDynamicPositioning, h, 0));
  h = healthy();
  h.control_bus_up = false;
  EXPECT_FALSE(m.request(ModeRequest::kDynamicPositioning, h, 0));
  h = healthy();
  h.thrusters_available = 0;
  EXPECT_FALSE(m.request(ModeRequest::kDynamicPositioning, h, 0));
  EXPECT_EQ(m.counters().engage_refused.value(), 3U);
  EXPECT_TRUE(m.request(ModeRequest::kDynamicPositioning, healthy(), 0));
  EXPECT_EQ(m.mode(), DpMode::kDynamicPositioning);
  EXPECT_TRUE(m.just_engaged());
  EXPECT_TRUE(m.request(ModeRequest::kStandby, healthy(), 0));
  EXPECT_EQ(m.mode(), DpMode::kStandby);
}

TEST(ModeLogicTest, EachLossDegradesAndClears) {
  ModeLogic m;
  m.init(2 * kNsPerS);
  ASSERT_TRUE(m.request(ModeRequest::kDynamicPositioning, healthy(), 0));
  for (int which = 0; which < 6; ++which) {
    Health h = healthy();
    switch (which) {
      case 0:
        h.dead_reckoning = true;
        break;
      case 1:
        h.heading_dead_reckoning = true;
        break;
      case 2:
        h.thrusters_available = 6;
        break;
      case 3:
        h.sensor_bus_up = false;
        break;
      case 4:
        h.control_bus_up = false;
        break;
      default:
        h.controller_ok = false;
        break;
    }
    m.update(h, 0);
    EXPECT_EQ(m.mode(), DpMode::kDpDegraded) << which;
    m.update(healthy(), 0);
    EXPECT_EQ(m.mode(), DpMode::kDynamicPositioning) << which;
  }
  EXPECT_EQ(m.counters().degraded_entries.value(), 6U);
  EXPECT_EQ(m.counters().recoveries.value(), 6U);
  // Operator loss alone does not degrade position keeping.
  Health h = healthy();
  h.operator_alive = false;
  m.update(h, 0);
  EXPECT_EQ(m.mode(), DpMode::kDynamicPositioning);
}

TEST(ModeLogicTest, InvalidEstimateOrNoThrusterFallsToStandby) {
  ModeLogic m;
  m.init(2 * kNsPerS);
  ASSERT_TRUE(m.request(ModeRequest::kDynamicPositioning, healthy(), 0));
  Health h = healthy();
  h.estimate_valid = false;
  m.update(h, 0);
  EXPECT_EQ(m.mode(), DpMode::kStandby);
  ASSERT_TRUE(m.request(ModeRequest::kDynamicPositioning, healthy(), 0));
  h = healthy();
  h.thrusters_available = 0;
  m.update(h, 0);
  EXPECT_EQ(m.mode(), DpMode::kDpDegraded);  // grace
  m.update(h, kNsPerS);
  EXPECT_EQ(m.mode(), DpMode::kDpDegraded);
  m.update(h, 2 * kNsPerS);
  EXPECT_EQ(m.mode(), DpMode::kStandby);
  // With the control bus down, no thruster is expected: DP degraded is held.
  ASSERT_TRUE(m.request(ModeRequest::kDynamicPositioning, healthy(), 3 * kNsPerS));
  h.control_bus_up = false;
  m.update(h, 3 * kNsPerS);
  m.update(h, 10 * kNsPerS);
  EXPECT_EQ(m.mode(), DpMode::kDpDegraded);
  EXPECT_EQ(m.counters().auto_standby.value(), 2U);
}

TEST(AlarmsTest, BitsAndNamesAreUnique) {
  AlarmMask all = 0;
  for (std::size_t b = 0; b < kAlarmCount; ++b) {
    const AlarmMask bit = alarm_bit(static_cast<Alarm>(b));
    EXPECT_EQ(all & bit, 0U);
    all |= bit;
    for (std::size_t c = b + 1; c < kAlarmCount; ++c) {
      EXPECT_STRNE(alarm_bit_name(b), alarm_bit_name(c));
    }
  }
  EXPECT_EQ(all, (AlarmMask{1U} << kAlarmCount) - 1U);  // the bits 0..kAlarmCount-1, no gap
  EXPECT_LE(kAlarmCount, kAlarmBits);                   // what DpStatus carries
  EXPECT_STREQ(alarm_bit_name(kAlarmCount), "reserved");
  EXPECT_STREQ(alarm_name(Alarm::kSetpointRefused), "setpoint_refused");
}

SetpointConfig model_config() {
  SetpointConfig c;
  c.natural_frequency_rad_s = 0.05;
  c.damping = 1.0;
  c.max_speed_m_s = 0.5;
  c.max_yaw_rate_rad_s = 0.0175;
  return c;
}

TEST(SetpointReferenceTest, RawStepIsTheTargetAtOnce) {
  SetpointReference r;
  SetpointConfig c = model_config();
  c.raw_step = true;
  ASSERT_EQ(r.init(c, 0.1), Status::kOk);
  r.reset(dp::Vector3{1.0, 2.0, 0.1});
  r.set_target(dp::Vector3{50.0, -20.0, 1.0});
  const dp::Vector3 p = r.step();
  EXPECT_DOUBLE_EQ(p.x(), 50.0);
  EXPECT_DOUBLE_EQ(p.y(), -20.0);
  EXPECT_DOUBLE_EQ(p.z(), 1.0);
}

TEST(SetpointReferenceTest, SmoothLimitedAndConverges) {
  SetpointReference r;
  ASSERT_EQ(r.init(model_config(), 0.1), Status::kOk);
  r.reset(dp::Vector3::Zero());
  r.set_target(dp::Vector3{100.0, 100.0, 1.5});
  double max_speed = 0.0;
  double max_rate = 0.0;
  double prev_x = 0.0;
  bool monotone = true;
  for (int i = 0; i < 20000; ++i) {
    const dp::Vector3 p = r.step();
    max_speed = std::max(max_speed, std::hypot(r.velocity().x(), r.velocity().y()));
    max_rate = std::max(max_rate, std::fabs(r.velocity().z()));
    monotone = monotone && p.x() >= prev_x - 1e-9;
    prev_x = p.x();
  }
  EXPECT_LE(max_speed, 0.5 + 1e-12);
  EXPECT_LE(max_rate, 0.0175 + 1e-12);
  EXPECT_GT(max_speed, 0.45);  // the limit is reached on a 141 m move
  EXPECT_TRUE(monotone);       // critically damped: no overshoot
  EXPECT_NEAR(r.position().x(), 100.0, 1e-3);
  EXPECT_NEAR(r.position().y(), 100.0, 1e-3);
  EXPECT_NEAR(r.position().z(), 1.5, 1e-4);
}

TEST(SetpointReferenceTest, HeadingGoesTheShortWayRound) {
  SetpointReference r;
  ASSERT_EQ(r.init(model_config(), 0.1), Status::kOk);
  r.reset(dp::Vector3{0.0, 0.0, 3.0});
  r.set_target(dp::Vector3{0.0, 0.0, -3.0});  // 0.28 rad through +-pi
  (void)r.step();
  for (int i = 0; i < 50; ++i) {
    (void)r.step();
  }
  EXPECT_GT(r.velocity().z(), 0.0);
  for (int i = 0; i < 10000; ++i) {
    (void)r.step();
  }
  EXPECT_NEAR(dp::wrap_to_pi(r.position().z() + 3.0), 0.0, 1e-4);
}

TEST(SetpointReferenceTest, BadParametersAreRefused) {
  SetpointReference r;
  SetpointConfig c = model_config();
  c.max_speed_m_s = 0.0;
  EXPECT_EQ(r.init(c, 0.1), Status::kInvalidArgument);
  c = model_config();
  c.natural_frequency_rad_s = std::nan("");
  EXPECT_EQ(r.init(c, 0.1), Status::kInvalidArgument);
  EXPECT_EQ(r.init(model_config(), 0.0), Status::kInvalidArgument);
}

}  // namespace
}  // namespace dp::app
