// OperatorPanel over MemoryBus: command policy, heartbeat, E2E-checked status decoding.
#include "firmware/operator/operator_panel.hpp"
#include "firmware/math/angles.hpp"
#include "tests/unit/app/test_keys.hpp"

#include <gtest/gtest.h>

#include "firmware/app/frame_decoder.hpp"
#include "firmware/app/frame_encoder.hpp"
#include "hal/can/memory_bus.hpp"
#include "tests/support/alloc_counter.hpp"

namespace dp::op {
namespace {

using Segment = hal::MemoryBusSegment<2, 256>;

struct Rig {
  Segment seg;
  Segment::Node panel_node;
  Segment::Node dpfw_node;
  OperatorPanel panel;
  app::FrameDecoder decoder;
  app::Inputs inputs;
  app::FrameEncoder encoder;
  TimeNs now{0};
  int commands{0};
  int heartbeats{0};
  int authenticators{0};
  std::array<ModeRequest, 64> modes{};

  static OperatorPanelConfig with_key(OperatorPanelConfig pc = {}) {
    pc.operator_key = test::test_operator_key();
    return pc;
  }
  explicit Rig(OperatorPanelConfig pc = with_key()) {
    EXPECT_EQ(seg.attach(panel_node), Status::kOk);
    EXPECT_EQ(seg.attach(dpfw_node), Status::kOk);
    EXPECT_EQ(panel.init(panel_node, pc), Status::kOk);
    app::DecoderConfig dc;
    dc.thruster_count = 1;
    EXPECT_EQ(decoder.init(dc), Status::kOk);
  }

  // One 100 ms cycle: the panel runs, the "dpfw" side decodes what it sent.
  void cycle(bool send_status = false, app::DpStatus st = {}) {
    if (send_status) {
      hal::CanFrame f{};
      ASSERT_EQ(encoder.dp_status(st, f), Status::kOk);
      ASSERT_EQ(dpfw_node.send(f, now + kNsPerS), Status::kOk);
      app::EstimateReport e{12.5, -3.25, 1.0, 0.1, -0.05};
      ASSERT_EQ(encoder.estimate_position(e, f), Status::kOk);
      ASSERT_EQ(dpfw_node.send(f, now + kNsPerS), Status::kOk);
      ASSERT_EQ(encoder.estimate_motion(e, f), Status::kOk);
      ASSERT_EQ(dpfw_node.send(f, now + kNsPerS), Status::kOk);
      ASSERT_EQ(app::FrameEncoder::heartbeat(protocol::kNodeDpfw, 5U, f), Status::kOk);
      ASSERT_EQ(dpfw_node.send(f, now + kNsPerS), Status::kOk);
      seg.deliver(now);
    }
    ASSERT_EQ(panel.run_cycle(now), Status::kOk);
    seg.deliver(now);
    hal::CanRxFrame rx{};
    while (dpfw_node.receive(rx) == Status::kOk) {
      if (rx.frame.id == protocol::kIdOperatorCommand + protocol::kIdAuthOffset) {
        ++authenticators;
      } else if (rx.frame.id == protocol::kIdOperatorCommand) {
        if (decoder.decode(rx, protocol::Bus::kControl, inputs) == Status::kOk &&
            static_cast<std::size_t>(commands) < modes.size()) {
          modes[static_cast<std::size_t>(commands)] = inputs.operator_command.value.mode;
        }
        ++commands;
      } else if (rx.frame.id == protocol::kIdHeartbeatBase + protocol::kNodeOperator) {
        ++heartbeats;
      }
    }
    now += 100 * kNsPerMs;
  }
};

TEST(OperatorPanelTest, NothingButHeartbeatBeforeTheFirstRequest) {
  Rig rig;
  for (int i = 0; i < 20; ++i) {
    rig.cycle();
  }
  EXPECT_EQ(rig.commands, 0);
  EXPECT_EQ(rig.heartbeats, 2);  // 1 s period
}

TEST(OperatorPanelTest, AMonitorSendsNoHeartbeat) {
  OperatorPanelConfig pc = Rig::with_key();
  pc.send_heartbeat = false;
  Rig rig(pc);
  for (int i = 0; i < 20; ++i) {
    rig.cycle(true);
  }
  EXPECT_EQ(rig.heartbeats, 0);
  EXPECT_EQ(rig.panel.counters().heartbeats_sent.value(), 0U);
  EXPECT_TRUE(rig.panel.status().status_valid);  // it still reads
}

// Issue 16: every command is followed by its authenticator; a panel without a key is a viewer.
TEST(OperatorPanelTest, CommandsCarryAuthenticatorsAndAViewerSendsNone) {
  Rig rig;
  ASSERT_TRUE(rig.panel.can_command());
  rig.panel.request(ModeRequest::kDynamicPositioning, 10.0, -20.0, 1.0);
  for (int i = 0; i < 5; ++i) rig.cycle();
  EXPECT_EQ(rig.commands, 5);
  EXPECT_EQ(rig.authenticators, 5);

  Rig viewer(OperatorPanelConfig{});
  EXPECT_FALSE(viewer.panel.can_command());
  viewer.panel.request(ModeRequest::kDynamicPositioning, 10.0, -20.0, 1.0);
  viewer.panel.request_acknowledge(0U, 0xFFU, true);
  for (int i = 0; i < 5; ++i) viewer.cycle();
  EXPECT_EQ(viewer.commands, 0);
  EXPECT_EQ(viewer.authenticators, 0);
  EXPECT_EQ(viewer.panel.counters().commands_unsigned.value(), 6U);
  EXPECT_EQ(viewer.panel.counters().commands_sent.value(), 0U);
}

TEST(OperatorPanelTest, ModeRequestRepeatedThenNoChange) {
  Rig rig;
  rig.panel.request(ModeRequest::kDynamicPositioning, 10.0, -20.0, 1.0);
  for (int i = 0; i < 6; ++i) {
    rig.cycle();
  }
  ASSERT_EQ(rig.commands, 6);
  // The first frame synchronises the E2E receiver (not yet valid), then DP twice, then NoChange.
  EXPECT_EQ(rig.modes[1], ModeRequest::kDynamicPositioning);
  EXPECT_EQ(rig.modes[2], ModeRequest::kDynamicPositioning);
  EXPECT_EQ(rig.modes[3], ModeRequest::kNoChange);
  EXPECT_EQ(rig.modes[5], ModeRequest::kNoChange);
  EXPECT_NEAR(rig.inputs.operator_command.value.north_m, 10.0, 0.05);
  EXPECT_NEAR(rig.inputs.operator_command.value.east_m, -20.0, 0.05);
  EXPECT_NEAR(rig.inputs.operator_command.value.heading_rad, 1.0, 1e-4);
  // Negative heading goes on the wire in [0, 2 pi).
  rig.panel.request(ModeRequest::kNoChange, 0.0, 0.0, -0.5);
  rig.cycle();
  EXPECT_NEAR(rig.inputs.operator_command.value.heading_rad, dp::kTwoPi - 0.5, 1e-4);
}

// Two OperatorCommands before the cycle took the first: the later one wins and the replaced one
// is counted (issue 19: nothing dropped silently).
TEST(OperatorPanelTest, ACommandReplacedBeforeTheCycleTookItIsCounted) {
  Rig rig;
  rig.panel.request(ModeRequest::kDynamicPositioning, 10.0, -20.0, 1.0);
  rig.cycle();  // the E2E receiver synchronises on the first frame
  rig.cycle();
  ASSERT_TRUE(rig.inputs.operator_command.fresh);
  EXPECT_EQ(rig.decoder.counters().operator_commands_superseded.value(), 0U);
  rig.cycle();  // nobody took the previous one
  EXPECT_EQ(rig.decoder.counters().operator_commands_superseded.value(), 1U);
  rig.inputs.operator_command.fresh = false;  // as DpNode does when it takes a command
  rig.cycle();
  EXPECT_EQ(rig.decoder.counters().operator_commands_superseded.value(), 1U);
  EXPECT_EQ(rig.inputs.operator_command.value.mode, ModeRequest::kNoChange);
}

// A reset from a panel without a setpoint of its own (dpctl reset-thrusters) is sent in
// mode_repeat frames and then nothing: a made-up setpoint would move the ship. From a panel
// with a setpoint, the reset carries it and the panel goes on with it.
TEST(OperatorPanelTest, ResetThrustersIsOneShotWithoutASetpoint) {
  Rig rig;
  rig.panel.request_reset_thrusters();
  for (int i = 0; i < 10; ++i) {
    rig.cycle();
  }
  ASSERT_EQ(rig.commands, 3);
  EXPECT_EQ(rig.modes[1], ModeRequest::kResetThrusters);
  EXPECT_EQ(rig.modes[2], ModeRequest::kResetThrusters);
  Rig held;
  held.panel.request(ModeRequest::kNoChange, 10.0, -20.0, 1.0);
  held.cycle();
  held.panel.request_reset_thrusters();
  for (int i = 0; i < 6; ++i) {
    held.cycle();
  }
  ASSERT_EQ(held.commands, 7);
  EXPECT_EQ(held.modes[1], ModeRequest::kResetThrusters);
  EXPECT_EQ(held.modes[3], ModeRequest::kResetThrusters);
  EXPECT_EQ(held.modes[4], ModeRequest::kNoChange);
  EXPECT_NEAR(held.inputs.operator_command.value.east_m, -20.0, 0.05);
}

TEST(OperatorPanelTest, DecodesStatusEstimateAndHeartbeat) {
  Rig rig;
  app::DpStatus st;
  st.mode = app::DpMode::kDpDegraded;
  st.active_alarms = 0x81'0000'0405U;  // alarms 0, 2, 10, 32 and 39 (ActiveAlarmsHigh)
  st.saturated_yaw = true;
  st.consequence = app::ConsequenceState::kAlarm;
  for (int i = 0; i < 3; ++i) {
    rig.cycle(true, st);
  }
  const DpStatusView& v = rig.panel.status();
  EXPECT_TRUE(v.status_valid);
  EXPECT_EQ(v.status.mode, app::DpMode::kDpDegraded);
  EXPECT_EQ(v.status.active_alarms, 0x81'0000'0405U);
  EXPECT_TRUE(v.status.saturated_yaw);
  EXPECT_FALSE(v.status.saturated_surge);
  EXPECT_EQ(v.status.consequence, app::ConsequenceState::kAlarm);
  EXPECT_TRUE(v.estimate_valid);
  EXPECT_NEAR(v.estimate.north_m, 12.5, 1e-3);
  EXPECT_NEAR(v.estimate.east_m, -3.25, 1e-3);
  EXPECT_NEAR(v.estimate.heading_rad, 1.0, 1e-4);
  EXPECT_TRUE(v.dpfw_alive);
  // Silence: status times out (1 s) and dpfw is declared gone (3 s).
  for (int i = 0; i < 40; ++i) {
    rig.cycle();
  }
  EXPECT_FALSE(rig.panel.status().status_valid);
  EXPECT_FALSE(rig.panel.status().dpfw_alive);
}

TEST(OperatorPanelTest, CorruptedStatusIsRejected) {
  Rig rig;
  hal::CanFrame f{};
  ASSERT_EQ(rig.encoder.dp_status(app::DpStatus{}, f), Status::kOk);
  f.data[3] ^= 0x10U;  // CRC no longer matches
  ASSERT_EQ(rig.dpfw_node.send(f, kNsPerS), Status::kOk);
  rig.seg.deliver(0);
  ASSERT_EQ(rig.panel.run_cycle(0), Status::kOk);
  EXPECT_EQ(rig.panel.counters().e2e_rejected.value(), 1U);
  EXPECT_FALSE(rig.panel.status().status_valid);
}

TEST(OperatorPanelTest, RunPhaseAllocatesNothingAndInitIsChecked) {
  Rig rig;
  rig.panel.request(ModeRequest::kDynamicPositioning, 1.0, 2.0, 0.3);
  test::AllocationWindow w;
  for (int i = 0; i < 1000; ++i) {
    rig.cycle(i % 2 == 0, app::DpStatus{});
  }
  EXPECT_EQ(w.allocations(), 0U);
  OperatorPanel p;
  EXPECT_EQ(p.run_cycle(0), Status::kNotInitialised);
  OperatorPanelConfig bad;
  bad.mode_repeat = 0;
  EXPECT_EQ(p.init(rig.panel_node, bad), Status::kInvalidArgument);
}

}  // namespace
}  // namespace dp::op
