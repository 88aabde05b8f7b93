#include <gtest/gtest.h>

#include <cmath>

#include "firmware/app/frame_encoder.hpp"
#include "firmware/protocol/e2e.hpp"
#include "firmware/protocol/signal_codec.hpp"

namespace {

using namespace dp::app;
using dp::Status;
namespace protocol = dp::protocol;

double field(const dp::hal::CanFrame& f, const char* signal) {
  const auto* m = protocol::match_frame(f.id, f.extended);
  return protocol::decode(*m->signal(signal), f.data).value;
}

TEST(FrameEncoder, ThrusterCommandCarriesE2eAReceiverAccepts) {
  FrameEncoder enc;
  protocol::E2eReceiver rx;
  protocol::E2eReceiverConfig cfg;
  cfg.data_id = protocol::kIdThrusterCommandBase + 2U;
  ASSERT_EQ(rx.init(cfg), Status::kOk);
  for (int i = 0; i < 20; ++i) {
    dp::hal::CanFrame f;
    ASSERT_EQ(enc.thruster_command(2, ThrusterCommand{true, -0.25, 4.0}, f), Status::kOk);
    EXPECT_EQ(f.id, protocol::kIdThrusterCommandBase + 2U);
    EXPECT_EQ(rx.on_frame(f.data, f.dlc, i * dp::kNsPerMs * 100), protocol::E2eState::kOk);
    EXPECT_NEAR(field(f, "DemandRatio"), -0.25, 1e-4);
    EXPECT_NEAR(field(f, "Azimuth"), 4.0, 1e-4);
    EXPECT_EQ(field(f, "Enable"), 1.0);
  }
  EXPECT_TRUE(rx.valid());
}

TEST(FrameEncoder, UnsafeValuesBecomeSafeAndAreCounted) {
  FrameEncoder enc;
  dp::hal::CanFrame f;
  ASSERT_EQ(enc.thruster_command(0, ThrusterCommand{true, NAN, 0.0}, f), Status::kOk);
  EXPECT_EQ(field(f, "Enable"), 0.0);
  EXPECT_EQ(field(f, "DemandRatio"), 0.0);
  EXPECT_EQ(enc.counters().non_finite.value(), 1U);
  ASSERT_EQ(enc.thruster_command(0, ThrusterCommand{true, 1.7, -0.5}, f), Status::kOk);
  EXPECT_NEAR(field(f, "DemandRatio"), 1.0, 1e-9);
  EXPECT_NEAR(field(f, "Azimuth"), 2.0 * M_PI - 0.5, 1e-4);  // wrapped, not clamped
  EXPECT_EQ(enc.counters().clamped.value(), 1U);
  EXPECT_EQ(enc.thruster_command(8, ThrusterCommand{}, f), Status::kInvalidArgument);
}

TEST(FrameEncoder, StatusEstimateAndCycleFrames) {
  FrameEncoder enc;
  dp::hal::CanFrame f;
  DpStatus s;
  s.mode = DpMode::kDynamicPositioning;
  s.active_alarms = 0xA5'8000'0001U;
  s.saturated_sway = true;
  s.consequence = ConsequenceState::kAlarm;
  ASSERT_EQ(enc.dp_status(s, f), Status::kOk);
  EXPECT_EQ(field(f, "Mode"), 1.0);
  EXPECT_EQ(field(f, "ActiveAlarms"), static_cast<double>(0x8000'0001U));
  EXPECT_EQ(field(f, "ActiveAlarmsHigh"), static_cast<double>(0xA5U));  // alarms 32-39
  EXPECT_EQ(field(f, "SaturatedSway"), 1.0);
  EXPECT_EQ(field(f, "SaturatedSurge"), 0.0);
  EXPECT_EQ(field(f, "ConsequenceState"), 2.0);
  EstimateReport e{100.004, -20.5, -0.1, 0.25, -0.05};
  ASSERT_EQ(enc.estimate_position(e, f), Status::kOk);
  EXPECT_NEAR(field(f, "EstNorth"), 100.004, 1e-3);
  ASSERT_EQ(enc.estimate_motion(e, f), Status::kOk);
  EXPECT_NEAR(field(f, "EstHeading"), 2.0 * M_PI - 0.1, 1e-4);
  ASSERT_EQ(enc.cycle_stats(CycleStatsReport{123.4, 56.0, 70000U}, f), Status::kOk);
  EXPECT_EQ(field(f, "Overruns"), 65535.0);  // clamped to the field
  ASSERT_EQ(FrameEncoder::heartbeat(0x10, 5, f), Status::kOk);
  EXPECT_EQ(f.id, 0x710U);
  EXPECT_EQ(f.dlc, 1U);
  EXPECT_EQ(FrameEncoder::heartbeat(200, 5, f), Status::kInvalidArgument);
}

TEST(FrameEncoder, AlertEventCarriesTheChangeAndTheUnacknowledgedBits) {
  FrameEncoder enc;
  dp::hal::CanFrame f;
  DpStatus s;
  s.alarm_unacknowledged = true;
  ASSERT_EQ(enc.dp_status(s, f), Status::kOk);
  EXPECT_EQ(field(f, "AlarmUnacknowledged"), 1.0);
  EXPECT_EQ(field(f, "WarningUnacknowledged"), 0.0);
  AlertChange c;
  c.alarm = Alarm::kThrusterMismatch;
  c.unit = 2U;
  c.state = AlertState::kRectifiedUnacknowledged;
  c.priority = AlertPriority::kAlarm;
  c.time_ns = 1234 * dp::kNsPerS + 560 * dp::kNsPerMs;
  ASSERT_EQ(enc.alert_event(c, false, f), Status::kOk);
  EXPECT_EQ(f.id, protocol::kIdDpAlertEvent);
  EXPECT_EQ(field(f, "AlertId"), static_cast<double>(Alarm::kThrusterMismatch));
  EXPECT_EQ(field(f, "Unit"), 2.0);
  EXPECT_EQ(field(f, "State"), 3.0);
  EXPECT_EQ(field(f, "Priority"), 1.0);
  EXPECT_EQ(field(f, "Repeat"), 0.0);
  EXPECT_NEAR(field(f, "Time"), 1234.5, 1e-6);  // 0.1 s ticks, truncated
  // A receiver with the data ID of 0x184 accepts it.
  protocol::E2eReceiver rx;
  protocol::E2eReceiverConfig rc;
  rc.data_id = static_cast<std::uint16_t>(protocol::kIdDpAlertEvent);
  rc.sync_frames = 1U;
  ASSERT_EQ(rx.init(rc), Status::kOk);
  EXPECT_EQ(rx.on_frame(f.data, f.dlc, 0), protocol::E2eState::kOk);
  // The 24-bit time wraps after 2^24 ticks (19.4 days) instead of being refused.
  c.time_ns = ((std::int64_t{1} << 24U) + 7) * 100 * dp::kNsPerMs;
  c.unit = kNoAlertUnit;
  ASSERT_EQ(enc.alert_event(c, true, f), Status::kOk);
  EXPECT_NEAR(field(f, "Time"), 0.7, 1e-6);
  EXPECT_EQ(field(f, "Unit"), 255.0);
  EXPECT_EQ(field(f, "Repeat"), 1.0);
  EXPECT_EQ(enc.counters().non_finite.value(), 0U);
}

TEST(FrameEncoder, VersionFrameCarriesTheFields) {
  FrameEncoder enc;
  dp::hal::CanFrame f;
  const dp::VersionFields v = dp::parse_version("3.14.159+gabcdef0123.dirty");
  ASSERT_TRUE(v.valid);
  ASSERT_EQ(enc.version(v, f), Status::kOk);
  EXPECT_EQ(f.id, protocol::kIdDpVersion);
  EXPECT_EQ(field(f, "Major"), 3.0);
  EXPECT_EQ(field(f, "Minor"), 14.0);
  EXPECT_EQ(field(f, "Patch"), 159.0);
  EXPECT_EQ(field(f, "Commit"), static_cast<double>(0xabcdef0U));
  EXPECT_EQ(field(f, "Dirty"), 1.0);
  EXPECT_EQ(field(f, "CommitKnown"), 1.0);
  EXPECT_EQ(enc.counters().clamped.value(), 0U);
}

// Issue 18: the observer's bias for the operator station's current arrow, at 100 N / 1 kN m.
TEST(FrameEncoder, EnvironmentFrameCarriesTheBias) {
  FrameEncoder enc;
  dp::hal::CanFrame f;
  ASSERT_EQ(enc.environment({true, 123456.0, -98765.0, -2.5e6}, f), Status::kOk);
  EXPECT_EQ(f.id, protocol::kIdDpEnvironment);
  EXPECT_EQ(field(f, "Valid"), 1.0);
  EXPECT_NEAR(field(f, "BiasNorth"), 123456.0, 50.0);
  EXPECT_NEAR(field(f, "BiasEast"), -98765.0, 50.0);
  EXPECT_NEAR(field(f, "BiasYaw"), -2.5e6, 500.0);
  EXPECT_EQ(enc.counters().clamped.value(), 0U);
  ASSERT_EQ(enc.environment({false, 1e9, 0.0, 0.0}, f), Status::kOk);  // beyond the field
  EXPECT_EQ(field(f, "Valid"), 0.0);
  EXPECT_NEAR(field(f, "BiasNorth"), 3276700.0, 1e-6);
  EXPECT_EQ(enc.counters().clamped.value(), 1U);
}

}  // namespace
