// DpNode over MemoryBus with a frame player: modes, loss reactions, setpoint refusal, zero heap
// allocations over 10 000 cycles and no NaN in any output frame.
#include "firmware/app/dp_node.hpp"
#include "firmware/app/frame_encoder.hpp"
#include "firmware/protocol/iso_address_claim.hpp"
#include "tests/unit/app/test_keys.hpp"

#include <gtest/gtest.h>

#include <string>

#include <cmath>

#include "firmware/operator/operator_panel.hpp"
#include "firmware/protocol/signal_codec.hpp"
#include "firmware/vessel/default_vessel.hpp"
#include "hal/can/memory_bus.hpp"
#include "hal/time/manual_clock.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/unit/app/frame_player.hpp"

namespace dp::app {
namespace {

using Segment = hal::MemoryBusSegment<4, 256>;
// A stall of the node long enough to overflow its 256-frame control queue, and chosen so that
// the feedback streams' gaps alias (16 + k frames, 1 < k <= max_delta): without the resync on
// the overflow this stall counted 12 lost feedback frames (2026-12-24; 60 cycles: 0, a gap
// beyond max_delta, wrong sequence).
constexpr int kStallCycles = 55;
using Node = Segment::Node;

struct Rig {
  Segment sensor_seg;
  Segment control_seg;
  Node fw_sensor;
  Node fw_control;
  Node player_sensor;
  Node player_control;
  Node panel_node;
  test::FramePlayer player;
  op::OperatorPanel panel;
  DpNode node;
  DpNodeConfig cfg;
  TimeNs now{0};
  std::size_t non_finite_signals{0};
  std::size_t frames_checked{0};
  bool check_frames{true};
  int iso_requests{0};  ///< ISO requests for the address claim seen on the sensor bus

  Rig() {
    EXPECT_EQ(sensor_seg.attach(fw_sensor), Status::kOk);
    EXPECT_EQ(sensor_seg.attach(player_sensor), Status::kOk);
    EXPECT_EQ(control_seg.attach(fw_control), Status::kOk);
    EXPECT_EQ(control_seg.attach(player_control), Status::kOk);
    EXPECT_EQ(control_seg.attach(panel_node), Status::kOk);
    EXPECT_EQ(vessel::default_vessel_node_config(cfg), Status::kOk);
    test::use_test_keys(cfg);
  }

  Status init() {
    op::OperatorPanelConfig pc{};
    pc.operator_key = test::test_operator_key();
    EXPECT_EQ(panel.init(panel_node, pc), Status::kOk);
    player.set_layout(cfg.allocator);
    return node.init(cfg, fw_sensor, fw_control);
  }

  void check(const hal::CanRxFrame& rx) {
    const protocol::MessageSpec* m = protocol::match_frame(rx.frame.id, rx.frame.extended);
    if (m == nullptr) {
      return;
    }
    ++frames_checked;
    for (const protocol::SignalSpec& s : m->signals) {
      if (!std::isfinite(protocol::decode(s, rx.frame.data).value)) {
        ++non_finite_signals;
      }
    }
  }

  void cycle() {
    (void)player.play_sensors(player_sensor, now);
    (void)player.play_control(player_control, now, cfg.allocator.thruster_count);
    (void)panel.run_cycle(now);  // reads last cycle's status, sends its command
    sensor_seg.deliver(now);
    control_seg.deliver(now);
    ASSERT_EQ(node.run_cycle(now), Status::kOk);
    control_seg.deliver(now);
    sensor_seg.deliver(now);
    hal::CanRxFrame rx{};
    while (player_control.receive(rx) == Status::kOk) {
      player.on_control_frame(rx);  // the drives follow their commands
      if (check_frames) {
        check(rx);
      }
    }
    while (player_sensor.receive(rx) == Status::kOk) {
      protocol::IsoRequest q{};
      if (protocol::decode_iso_request(rx.frame, q) == Status::kOk) {
        iso_requests += q.pgn == protocol::kPgnIsoAddressClaim &&
                                q.source == protocol::kNullAddress &&
                                q.destination == protocol::kGlobalAddress
                            ? 1
                            : 1000;  // anything else: a wrong request
      }
    }
    now += cfg.period_ns;
  }

  void run(int n) {
    for (int i = 0; i < n; ++i) {
      cycle();
    }
  }

  bool alarm(Alarm a) const { return (node.telemetry().active_alarms & alarm_bit(a)) != 0U; }

  void engage_here() {
    const DpNodeTelemetry& t = node.telemetry();
    panel.request(ModeRequest::kDynamicPositioning, t.eta.x(), t.eta.y(), t.eta.z());
  }
};

// The default is the paper's law (lambdas, N = 3, Table 2 model, Table 3 limits) with the
// station-keeping tuning of firmware/config/vessels/paper_ship_76m/controller.json (issue 12).
TEST(DpNodeTest, DefaultConfigIsThePaperLawWithTheShipTuning) {
  DpNodeConfig c;
  ASSERT_EQ(vessel::default_vessel_node_config(c), Status::kOk);
  EXPECT_DOUBLE_EQ(c.nmpc.horizon_s, 12.0);
  EXPECT_EQ(c.nmpc.axis_horizon_s, (dp::Vector3{0.0, 0.0, 9.0}));  // 0: horizon_s
  EXPECT_EQ(c.demand_filter_time_constant_s, (dp::Vector3{1.5, 1.5, 1.0}));
  EXPECT_DOUBLE_EQ(c.estimator.wind_feedforward_time_constant_s, 10.0);
  EXPECT_EQ(c.alarm_settings.saturation_ns, 5 * kNsPerS);
  EXPECT_EQ(c.alarm_settings.reference_rejected_ns, 3 * kNsPerS);
  EXPECT_DOUBLE_EQ(c.nmpc.lambda1, 1.0);
  EXPECT_DOUBLE_EQ(c.nmpc.lambda2, 0.0005);
  EXPECT_DOUBLE_EQ(c.nmpc.lambda3, 0.0);
  EXPECT_DOUBLE_EQ(c.limits.max_abs.x(), 1.0e6);
  EXPECT_DOUBLE_EQ(c.limits.max_abs.y(), 3.0e5);
  EXPECT_DOUBLE_EQ(c.limits.max_abs.z(), 7.62e6);
  EXPECT_DOUBLE_EQ(c.model_mass(0, 0), 5.3122e6);
  EXPECT_DOUBLE_EQ(c.model_damping(1, 2), -4.3933e6);
  EXPECT_EQ(c.period_ns, 100 * kNsPerMs);
  EXPECT_EQ(c.decoder.thruster_count, c.allocator.thruster_count);
  EXPECT_EQ(c.controller_kind, builtin_controller("nmpc_constrained"));
  EXPECT_EQ(c.nmpc.output_weight, (dp::Vector3{1.0, 1.0, 1.0e5}));
  EXPECT_EQ(c.alarm_settings.consequence_ns, 10 * kNsPerS);
  EXPECT_EQ(c.alarm_settings.standby_degraded_ns, 5 * kNsPerS);
  const char* field = nullptr;
  EXPECT_EQ(validate_node_config(c, &field), Status::kOk);
}

TEST(DpNodeTest, InvalidConfigIsRefusedWithTheFieldName) {
  DpNodeConfig c;
  ASSERT_EQ(vessel::default_vessel_node_config(c), Status::kOk);
  c.allocator.thruster_count = 2;
  const char* field = nullptr;
  EXPECT_EQ(validate_node_config(c, &field), Status::kInvalidArgument);
  ASSERT_NE(field, nullptr);
  EXPECT_STREQ(field, "allocator.thruster_count");
  Rig rig;
  rig.cfg.controller_kind = static_cast<ControllerKind>(kControllerCount);  // no such row
  EXPECT_EQ(validate_node_config(rig.cfg, &field), Status::kInvalidArgument);
  EXPECT_STREQ(field, "controller_kind");
  EXPECT_EQ(rig.init(), Status::kInvalidArgument);
  EXPECT_EQ(rig.node.run_cycle(0), Status::kNotInitialised);
}

// period_ns is the one period: init pushes it into the estimator and the allocator, whatever
// their own fields said, and the node runs on it.
TEST(DpNodeTest, InitPushesTheOnePeriodIntoTheModules) {
  // 50 ms was refused until the fluid memory's stability check looked 64 periods ahead
  // instead of 6.4 s (3.2 s at 50 ms is too short for its transient).
  for (const TimeNs period_ns : {50 * kNsPerMs, 100 * kNsPerMs, 200 * kNsPerMs}) {
    SCOPED_TRACE(period_ns);
    Rig rig;
    rig.cfg.period_ns = period_ns;
    rig.cfg.allocator.period_s = 7.0;  // overwritten, not a conflict
    rig.cfg.estimator.observer.period_s = 0.3;
    rig.cfg.estimator.memory.period_s = 0.0;
    ASSERT_EQ(rig.init(), Status::kOk);
    const DpNodeConfig& c = rig.node.config();
    EXPECT_EQ(c.period_ns, period_ns);
    EXPECT_DOUBLE_EQ(control_period_s(c), static_cast<double>(period_ns) * 1e-9);
    EXPECT_EQ(c.allocator.period_s, control_period_s(c));
    EXPECT_EQ(c.estimator.observer.period_s, control_period_s(c));
    EXPECT_EQ(c.estimator.memory.period_s, control_period_s(c));
    EXPECT_EQ(rig.node.allocator().config().period_s, control_period_s(c));
    rig.run(30);  // the estimator runs at this rate: still where the player puts the ship
    EXPECT_TRUE(rig.node.telemetry().estimate_valid);
    EXPECT_NEAR(rig.node.telemetry().eta.x(), 0.0, 0.5);
  }
}

TEST(DpNodeTest, RefusedInitNamesThePart) {
  Rig rig;
  rig.cfg.decoder.sources[kMruDevice] = {30, 31, kNoSource};  // the MRU row has one unit
  EXPECT_EQ(rig.init(), Status::kInvalidArgument);
  ASSERT_NE(rig.node.refused_part(), nullptr);
  EXPECT_NE(std::string(rig.node.refused_part()).find("decoder"), std::string::npos);
  Rig bad_period;
  bad_period.cfg.period_ns = 0;
  EXPECT_EQ(bad_period.init(), Status::kInvalidArgument);
  ASSERT_NE(bad_period.node.refused_part(), nullptr);
  EXPECT_STREQ(bad_period.node.refused_part(), "period_ns");
  Rig good;
  ASSERT_EQ(good.init(), Status::kOk);
  EXPECT_EQ(good.node.refused_part(), nullptr);
}

TEST(DpNodeTest, StandbyCommandsZeroAndDisabled) {
  Rig rig;
  ASSERT_EQ(rig.init(), Status::kOk);
  rig.run(30);
  const DpNodeTelemetry& t = rig.node.telemetry();
  EXPECT_EQ(t.mode, DpMode::kStandby);
  EXPECT_TRUE(t.estimate_valid);
  EXPECT_NEAR(t.eta.x(), 0.0, 0.5);
  EXPECT_NEAR(t.eta.y(), 0.0, 0.5);
  EXPECT_NEAR(t.eta.z(), 0.5, 0.02);
  for (std::size_t k = 0; k < t.thruster_count; ++k) {
    EXPECT_FALSE(t.thruster[k].enable);
    EXPECT_EQ(t.thruster[k].demand_ratio, 0.0);
    EXPECT_TRUE(t.thruster_available[k]);
  }
  EXPECT_FALSE(rig.alarm(Alarm::kOperatorHeartbeatLost));
  EXPECT_FALSE(rig.alarm(Alarm::kDeadReckoning));
  EXPECT_FALSE(rig.alarm(Alarm::kEstimatorInvalid));
  // 7 thruster commands + status + 2 estimates + cycle stats + heartbeat. The start-up's
  // conditions (thruster feedback not yet seen, the estimator not yet valid) are inside the
  // start-up window (the longest loss timeout, 3 s): counted, not alerts.
  EXPECT_EQ(rig.node.alerts().standing(), 0U);
  EXPECT_GT(rig.node.alerts().counters().startup_inhibited.value(), 0U);
  EXPECT_EQ(rig.node.alerts().counters().raises.value(), 0U);
  EXPECT_EQ(t.frames_sent, 2U * t.thruster_count + 6U);  // + DpSetpoint
  EXPECT_EQ(rig.panel.status().status.mode, DpMode::kStandby);
  EXPECT_TRUE(rig.panel.status().status_valid);
  EXPECT_TRUE(rig.panel.status().dpfw_alive);
}

TEST(DpNodeTest, VersionReachesThePanelOncePerSecond) {
  Rig rig;
  ASSERT_EQ(rig.init(), Status::kOk);
  rig.node.set_version(dp::parse_version("0.7.2+g89abcdef0123"));
  rig.run(2);  // cycle 0 sends DpVersion; the panel reads it in cycle 1
  const auto& v = rig.panel.status();
  ASSERT_TRUE(v.version_valid);
  EXPECT_EQ(v.version.minor, 7U);
  EXPECT_EQ(v.version.patch, 2U);
  EXPECT_EQ(v.version.commit, 0x89abcdeU);
  EXPECT_TRUE(v.version.commit_known);
  EXPECT_FALSE(v.version.dirty);
  const std::uint32_t without = rig.node.telemetry().frames_sent;  // cycle 1: none
  rig.run(8);  // cycles 2..9 (100 ms): none either
  EXPECT_EQ(rig.node.telemetry().frames_sent, without);
  rig.run(1);  // cycle 10, 1 s after the first: DpVersion, DpEnvironment and DpDatum
  EXPECT_EQ(rig.node.telemetry().frames_sent, without + 3U);
  EXPECT_TRUE(rig.panel.status().version_valid);
}

// Issue 14: no site given, the ship 14 000 km from the package's datum (off Sydney). The datum
// moves to the first fix and goes out in DpDatum; while DP is engaged it stays, however far the
// ship goes; back in STANDBY it moves to the ship again, and DpDatum says so in that cycle.
TEST(DpNodeTest, DatumFollowsTheShipInStandbyAndStaysInDp) {
  Rig rig;
  ASSERT_GT(rig.cfg.estimator.datum_follow_m, 0.0);  // the package's default
  rig.player.set_site(-33.86, 151.21);
  ASSERT_EQ(rig.init(), Status::kOk);
  rig.run(50);
  const op::DpStatusView& v = rig.panel.status();
  ASSERT_TRUE(v.estimate_valid);
  ASSERT_TRUE(v.datum_valid);
  EXPECT_TRUE(v.datum.follows);
  // At the first fix, an antenna's (lever arms up to 21 m from the CO), on the 1e-5 deg grid.
  estimation::LocalFrame site;
  ASSERT_EQ(site.init(-33.86 * kRadPerDeg, 151.21 * kRadPerDeg), Status::kOk);
  EXPECT_LE(
      site.to_ned(v.datum.latitude_deg * kRadPerDeg, v.datum.longitude_deg * kRadPerDeg).norm(),
      22.0);
  const double first_lat_deg = v.datum.latitude_deg;
  EXPECT_NEAR(std::round(first_lat_deg / 1e-5) * 1e-5, first_lat_deg, 1e-9);
  EXPECT_NEAR(rig.node.telemetry().datum_lat_deg, v.datum.latitude_deg, 1e-9);
  EXPECT_LE(std::hypot(v.estimate.north_m, v.estimate.east_m), 22.0);
  rig.engage_here();
  rig.run(20);
  ASSERT_EQ(rig.node.mode(), DpMode::kDynamicPositioning);
  // The ship is carried 1400 m north at 2 m/s (the player's truth, whatever the thrusters do).
  rig.check_frames = false;
  for (int i = 0; i < 7000; ++i) {
    rig.player.north_m += 0.2;
    rig.cycle();
  }
  ASSERT_NE(rig.node.mode(), DpMode::kStandby);  // DP (degraded: the thrusters cannot hold it)
  EXPECT_DOUBLE_EQ(v.datum.latitude_deg, first_lat_deg);  // kept while engaged
  EXPECT_GT(rig.node.telemetry().eta.x(), 1300.0);
  // Where the estimate is (the ship is dragged against its thrust: the estimate lags the fixes).
  estimation::LocalFrame engaged_datum;
  ASSERT_EQ(
      engaged_datum.init(v.datum.latitude_deg * kRadPerDeg, v.datum.longitude_deg * kRadPerDeg),
      Status::kOk);
  double lat = 0.0;
  double lon = 0.0;
  engaged_datum.to_geodetic(rig.node.telemetry().eta.head<2>(), lat, lon);
  rig.panel.request(ModeRequest::kStandby, 0.0, 0.0, 0.0);
  rig.run(5);
  ASSERT_EQ(rig.node.mode(), DpMode::kStandby);
  // Moved to the ship: > 1300 m north of the first datum (0.0117 deg).
  EXPECT_GT(v.datum.latitude_deg, first_lat_deg + 0.0117);
  EXPECT_NEAR(v.datum.latitude_deg, lat * kDegPerRad, 2e-5);  // the grid, and 5 cycles
  EXPECT_NEAR(v.datum.longitude_deg, lon * kDegPerRad, 2e-5);
  EXPECT_LE(std::hypot(rig.node.telemetry().eta.x(), rig.node.telemetry().eta.y()), 5.0);
  EXPECT_NEAR(v.datum.latitude_deg, rig.node.telemetry().datum_lat_deg, 1e-9);
}

// Issue 14: the sensors are bound by NAME. dpfw asks every device to claim (once, at start,
// from the null address); a device of another NAME at GNSS 1's address raises
// sensor_address_conflict naming gnss 1, held until GNSS 1 has had its address back for the
// hold time.
TEST(DpNodeTest, AStrangerAtASensorsAddressRaisesTheConflictNamingTheSensor) {
  Rig rig;
  const std::uint8_t gnss1 = rig.cfg.decoder.sources[kGnssDevice][0];
  const protocol::IsoName gnss1_name = rig.cfg.decoder.names[kGnssDevice][0];
  ASSERT_NE(gnss1_name, 0U) << "the package binds GNSS 1 by NAME";
  ASSERT_EQ(rig.init(), Status::kOk);
  rig.run(30);
  EXPECT_EQ(rig.iso_requests, 1) << "one request, in the first cycle";
  EXPECT_EQ(rig.node.counters().claim_requests_sent.value(), 1U);
  EXPECT_FALSE(rig.alarm(Alarm::kSensorAddressConflict));
  auto claim = [&](protocol::IsoName name, std::uint8_t src) {
    hal::CanFrame f{};
    ASSERT_EQ(protocol::encode_address_claim(name, src, f), Status::kOk);
    ASSERT_EQ(rig.player_sensor.send(f, rig.now + rig.cfg.period_ns), Status::kOk);
  };
  claim(gnss1_name, gnss1);  // where expected: nothing happens
  rig.run(1);
  EXPECT_FALSE(rig.alarm(Alarm::kSensorAddressConflict));
  claim(0x4078910000C00001ULL, gnss1);  // a stranger takes it
  rig.run(1);
  ASSERT_TRUE(rig.alarm(Alarm::kSensorAddressConflict));
  const std::size_t bit = static_cast<std::size_t>(Alarm::kSensorAddressConflict);
  EXPECT_EQ(rig.node.telemetry().alarm_units[bit], 1U << sensor_unit_bit(kGnssDevice, 0));
  EXPECT_EQ(rig.node.decoder().address_book().address(kGnssDevice, 0), kNoSource);
  rig.run(12);  // the player's 1 Hz fixes from that address: refused
  EXPECT_GT(rig.node.decoder().counters().unknown_source.value(), 0U)
      << "the fixes from its address are refused";
  claim(gnss1_name, gnss1);  // GNSS 1 wins it back
  const int hold_cycles =
      static_cast<int>(rig.cfg.alarm_settings.address_conflict_hold_ns / rig.cfg.period_ns);
  rig.run(hold_cycles - 1);
  EXPECT_TRUE(rig.alarm(Alarm::kSensorAddressConflict)) << "held";
  rig.run(3);
  EXPECT_FALSE(rig.alarm(Alarm::kSensorAddressConflict));
  EXPECT_EQ(rig.node.decoder().address_book().address(kGnssDevice, 0), gnss1);
}

// Issue 13: a node flooding an identifier of the control bus, as its monitor reports it: the
// alert names the bus, and clears after the hold once the flood stopped.
TEST(DpNodeTest, ABabblerOnTheControlBusRaisesItsAlarmNamingTheBus) {
  Rig rig;
  ASSERT_EQ(rig.init(), Status::kOk);
  rig.run(30);
  EXPECT_FALSE(rig.alarm(Alarm::kBusBabbler));
  BusLoadReport r{};
  r.valid = true;
  r.window_ns = kNsPerS;
  r.frames = 2300U;
  r.top_id = 0x001U;
  r.top_frames = 2000U;
  r.sequence = 1U;
  rig.node.set_bus_load(protocol::Bus::kControl, r, rig.now);
  rig.run(1);
  ASSERT_TRUE(rig.alarm(Alarm::kBusBabbler));
  const std::size_t bit = static_cast<std::size_t>(Alarm::kBusBabbler);
  EXPECT_EQ(rig.node.telemetry().alarm_units[bit], 1U << 1U) << "unit 1: the control bus";
  EXPECT_EQ(rig.node.babbler(protocol::Bus::kControl).last_id(), 0x001U);
  r.top_frames = 10U;  // the flood stopped
  r.sequence = 2U;
  rig.node.set_bus_load(protocol::Bus::kControl, r, rig.now);
  rig.run(static_cast<int>(rig.cfg.babbler.hold_ns / rig.cfg.period_ns) - 2);
  EXPECT_TRUE(rig.alarm(Alarm::kBusBabbler)) << "held";
  rig.node.set_bus_load(protocol::Bus::kControl, r, rig.now);  // the monitor keeps reporting
  rig.run(4);
  EXPECT_FALSE(rig.alarm(Alarm::kBusBabbler));
}

// Issue 13: a sensor bus that loses a quarter of its frames (every 4th frame with a SID) is
// one alert naming the sensor bus, raised within 2 s; a sensor that does not count its SID and
// a sensor that falls silent are no bus fault.
TEST(DpNodeTest, ASensorBusLosingFramesIsOneAlertNamingTheBus) {
  Rig rig;
  rig.player.counting_sids = true;
  ASSERT_EQ(rig.init(), Status::kOk);
  rig.run(100);
  EXPECT_FALSE(rig.alarm(Alarm::kSensorBusFrameLoss));
  EXPECT_GT(rig.node.decoder().counters().sid_received.value(), 400U);
  EXPECT_EQ(rig.node.decoder().counters().sid_lost.value(), 0U);
  rig.player.gyro_on = false;  // every gyro silent: their own timeouts, not the bus's
  rig.run(50);
  EXPECT_FALSE(rig.alarm(Alarm::kSensorBusFrameLoss));
  rig.player.gyro_on = true;
  rig.run(100);
  rig.player.sensor_drop_every = 4U;
  int raised_after = -1;
  for (int i = 0; i < 40 && raised_after < 0; ++i) {
    rig.run(1);
    if (rig.alarm(Alarm::kSensorBusFrameLoss)) raised_after = i + 1;
  }
  ASSERT_GT(raised_after, 0) << "raised";
  EXPECT_LE(raised_after, 20) << "within 2 s";
  EXPECT_FALSE(rig.alarm(Alarm::kControlBusFrameLoss));
  rig.run(100);
  EXPECT_NEAR(rig.node.frame_loss(protocol::Bus::kSensor).last_ratio(), 0.25, 0.03);
  rig.player.sensor_drop_every = 0U;
  const int clear_cycles = static_cast<int>(
      (rig.cfg.frame_loss.window_ns + rig.cfg.frame_loss.hold_ns) / rig.cfg.period_ns);
  rig.run(clear_cycles + 20);
  EXPECT_FALSE(rig.alarm(Alarm::kSensorBusFrameLoss)) << "cleared after the window and the hold";
  EXPECT_EQ(rig.node.frame_loss(protocol::Bus::kSensor).counters().lossy.value() > 0U, true);
}

TEST(DpNodeTest, ASensorThatDoesNotCountItsSidIsNoBusFault) {
  Rig rig;  // the player's SIDs stay 0, as some devices send them
  ASSERT_EQ(rig.init(), Status::kOk);
  rig.player.sensor_drop_every = 4U;
  rig.run(200);
  EXPECT_FALSE(rig.alarm(Alarm::kSensorBusFrameLoss));
  EXPECT_EQ(rig.node.decoder().counters().sid_received.value(), 0U);
}

// Issue 13: a control bus that loses every 10th thruster feedback frame (E2E counters) is one
// alert naming the control bus; the feedback stays valid (gaps inside the E2E max_delta).
TEST(DpNodeTest, AControlBusLosingFramesIsOneAlertNamingTheBus) {
  Rig rig;
  ASSERT_EQ(rig.init(), Status::kOk);
  rig.run(100);
  rig.engage_here();
  rig.run(20);
  EXPECT_FALSE(rig.alarm(Alarm::kControlBusFrameLoss));
  rig.player.feedback_drop_every = 10U;
  rig.run(30);
  EXPECT_TRUE(rig.alarm(Alarm::kControlBusFrameLoss));
  EXPECT_FALSE(rig.alarm(Alarm::kSensorBusFrameLoss));
  EXPECT_FALSE(rig.alarm(Alarm::kThrusterFeedbackLost));
  EXPECT_EQ(rig.node.mode(), DpMode::kDynamicPositioning);
  rig.run(100);
  EXPECT_NEAR(rig.node.frame_loss(protocol::Bus::kControl).last_ratio(), 0.10, 0.02);
}

// Issue 13: a stall long enough for the node's receive queue to overflow drops a run of frames
// of every stream the 4-bit E2E counters cannot measure (16 + k lost look like k). The first
// frame after the overflow says so (CanRxFrame::after_overflow, the kernel's SO_RXQ_OVFL): every
// sequence of the bus starts again, so nothing is accepted in sequence across the gap and no
// loss is counted for it (kStallCycles: without the resync, 12 frames counted lost).
TEST(DpNodeTest, AReceiveQueueOverflowRestartsTheSequencesInsteadOfAliasing) {
  Rig rig;
  rig.fw_control.stamp_at_receive(true);  // as SocketCanBus: the backlog looks fresh
  ASSERT_EQ(rig.init(), Status::kOk);
  rig.run(50);
  auto feedback_lost = [&] {
    std::uint64_t lost = 0U;
    for (std::size_t k = 0; k < rig.cfg.allocator.thruster_count; ++k) {
      lost += rig.node.decoder().thruster_e2e(k).counters().lost_frames.value();
    }
    return lost;
  };
  ASSERT_EQ(feedback_lost(), 0U);
  const std::uint64_t drops0 = rig.fw_control.stats().rx_kernel_drops.value();
  // The node stalls: the drives and the panel go on, its queue (256 frames) fills and drops.
  for (int i = 0; i < kStallCycles; ++i) {
    (void)rig.player.play_control(rig.player_control, rig.now, rig.cfg.allocator.thruster_count);
    (void)rig.panel.run_cycle(rig.now);
    rig.control_seg.deliver(rig.now);
    rig.now += rig.cfg.period_ns;
  }
  ASSERT_GT(rig.fw_control.stats().rx_kernel_drops.value(), drops0);
  rig.run(30);  // the backlog drains (max_frames_per_bus_per_cycle), then live frames
  EXPECT_EQ(rig.node.decoder().counters().receive_gaps.value(), 1U);
  for (std::size_t k = 0; k < rig.cfg.allocator.thruster_count; ++k) {
    EXPECT_EQ(rig.node.decoder().thruster_e2e(k).counters().resyncs.value(), 1U) << k;
    EXPECT_TRUE(rig.node.decoder().thruster_e2e(k).valid()) << k;
  }
  std::printf("stall %d cycles: kernel drops %u, E2E resyncs %u, timeouts %u, lost %llu\n",
              kStallCycles,
              static_cast<unsigned>(rig.fw_control.stats().rx_kernel_drops.value() - drops0),
              static_cast<unsigned>(rig.node.decoder().thruster_e2e(0).counters().resyncs.value()),
              static_cast<unsigned>(rig.node.decoder().thruster_e2e(0).counters().timeouts.value()),
              static_cast<unsigned long long>(feedback_lost()));
  EXPECT_EQ(feedback_lost(), 0U) << "a gap of unknown length is no counted loss";
  EXPECT_FALSE(rig.alarm(Alarm::kControlBusFrameLoss));
}

// Issue 13: a redundant pair's standby takes the active one's datum (DpDatum) only when its
// authenticator (DpDatumAuth, dpfw's key) verifies it; a forged datum moves nothing and raises
// frame_auth_rejected naming the pair's frames. The test plays the active instance A.
// The active instance A of a pair, played for the B under test: its frames, signed with dpfw's
// key as A signs them.
struct PlayedPeerA {
  FrameEncoder encoder;
  security::AuthSigner signer;
  PeerState state{RedundancyRole::kActive, RedundancyHealth::kFull};
  PlayedPeerA() { EXPECT_EQ(signer.init(test::test_dpfw_key()), Status::kOk); }
  /// f and its authenticator on `bus`, at the rig's time.
  void send_signed(Rig& rig, Node& bus, const hal::CanFrame& f) {
    hal::CanFrame auth{};
    ASSERT_EQ(signer.sign(f, rig.now, auth), Status::kOk);
    ASSERT_EQ(bus.send(f, rig.now + rig.cfg.period_ns), Status::kOk);
    ASSERT_EQ(bus.send(auth, rig.now + rig.cfg.period_ns), Status::kOk);
  }
};

TEST(DpNodeTest, AStandbyTakesOnlyASignedDatum) {
  Rig rig;
  rig.cfg.redundancy.enabled = true;
  rig.cfg.redundancy.instance = 1U;  // B
  ASSERT_EQ(rig.init(), Status::kOk);
  PlayedPeerA a;
  auto a_cycles = [&](int n, const DatumReport* datum, bool sign_datum) {
    for (int i = 0; i < n; ++i) {
      hal::CanFrame f{};
      ASSERT_EQ(a.encoder.redundancy(0U, a.state, f), Status::kOk);
      a.send_signed(rig, rig.player_control, f);
      if (datum != nullptr) {
        ASSERT_EQ(a.encoder.datum(*datum, f), Status::kOk);
        if (sign_datum) {
          a.send_signed(rig, rig.player_control, f);
        } else {
          ASSERT_EQ(rig.player_control.send(f, rig.now + rig.cfg.period_ns), Status::kOk);
        }
      }
      rig.cycle();
    }
  };
  a_cycles(40, nullptr, false);
  ASSERT_EQ(rig.node.redundancy().role(), RedundancyRole::kStandby);
  const double lat0 = rig.node.telemetry().datum_lat_deg;
  const double lon0 = rig.node.telemetry().datum_lon_deg;
  DatumReport signed_datum{};
  signed_datum.latitude_deg = std::round((lat0 + 0.002) * 1e5) / 1e5;
  signed_datum.longitude_deg = std::round((lon0 - 0.003) * 1e5) / 1e5;
  a_cycles(10, &signed_datum, true);
  EXPECT_NEAR(rig.node.telemetry().datum_lat_deg, signed_datum.latitude_deg, 1e-7);
  EXPECT_NEAR(rig.node.telemetry().datum_lon_deg, signed_datum.longitude_deg, 1e-7);
  EXPECT_FALSE(rig.alarm(Alarm::kFrameAuthRejected));
  DatumReport forged = signed_datum;
  forged.latitude_deg += 0.01;  // about 1.1 km north
  a_cycles(20, &forged, false);
  EXPECT_NEAR(rig.node.telemetry().datum_lat_deg, signed_datum.latitude_deg, 1e-7)
      << "the forged datum is not taken";
  ASSERT_TRUE(rig.alarm(Alarm::kFrameAuthRejected));
  EXPECT_EQ(rig.node.telemetry().alarm_units[static_cast<std::size_t>(Alarm::kFrameAuthRejected)],
            1U << 3U)
      << "unit 3: the pair's frames";
  EXPECT_EQ(rig.node.redundancy().role(), RedundancyRole::kStandby);
}

// Issue 13: a pair's second path. The standby (B) hears the active one's state on the sensor
// bus too; with its control bus frames lost (a filter: every drive still heard) it stays the
// standby in full health, allocates nothing in that run phase, and raises nothing; silent on
// both buses, the peer is gone and B takes over.
TEST(DpNodeTest, AStandbyHearsTheActiveOneOnTheSensorBusToo) {
  Rig rig;
  rig.cfg.redundancy.enabled = true;
  rig.cfg.redundancy.instance = 1U;  // B
  ASSERT_TRUE(rig.cfg.redundancy.state_on_sensor_bus);
  ASSERT_EQ(rig.init(), Status::kOk);
  PlayedPeerA a;
  auto a_cycles = [&](int n, bool control, bool sensor) {
    for (int i = 0; i < n; ++i) {
      hal::CanFrame f{};
      ASSERT_EQ(a.encoder.redundancy(0U, a.state, f), Status::kOk);
      if (control) {
        a.send_signed(rig, rig.player_control, f);
      }
      if (sensor) {
        a.send_signed(rig, rig.player_sensor, f);
      }
      rig.cycle();
    }
  };
  a_cycles(40, true, true);
  ASSERT_EQ(rig.node.redundancy().role(), RedundancyRole::kStandby);
  const std::uint32_t via_sensor0 = rig.node.decoder_counters().peer_states_via_sensor.value();
  EXPECT_GT(via_sensor0, 30U);
  {
    test::AllocationWindow window;
    a_cycles(100, false, true);  // A's control bus frames lost
    EXPECT_EQ(window.allocations(), 0U);
  }
  EXPECT_EQ(rig.node.redundancy().role(), RedundancyRole::kStandby);
  EXPECT_TRUE(rig.node.redundancy().peer_alive());
  EXPECT_EQ(rig.node.outputs().redundancy.health, RedundancyHealth::kFull);
  EXPECT_EQ(rig.node.decoder_counters().peer_states_via_sensor.value(), via_sensor0 + 100U);
  EXPECT_FALSE(rig.alarm(Alarm::kControlBusSplit)) << "every drive heard: no cut";
  EXPECT_FALSE(rig.alarm(Alarm::kFrameAuthRejected));
  EXPECT_EQ(rig.node.peer_sensor_auth().counters(0U).mac_mismatch.value(), 0U);
  // Silent on both buses: B takes over after the peer timeout (0.4 s) and its claim window.
  rig.run(10);
  EXPECT_EQ(rig.node.redundancy().role(), RedundancyRole::kActive);
}

// Issue 18: the observer's bias reaches the panel once per second (the station's current arrow).
TEST(DpNodeTest, EnvironmentForceReachesThePanel) {
  Rig rig;
  ASSERT_EQ(rig.init(), Status::kOk);
  rig.run(1);
  EXPECT_FALSE(rig.panel.status().environment_valid);  // the observer is not yet initialised
  rig.run(50);  // cycles 1..50: cycle 50 sends DpEnvironment (every 10th)
  const app::EnvironmentReport sent = rig.node.outputs().environment;
  EXPECT_TRUE(sent.valid);
  rig.run(1);  // the panel reads it
  const op::DpStatusView& v = rig.panel.status();
  ASSERT_TRUE(v.environment_valid);
  EXPECT_NEAR(v.environment.bias_north_N, sent.bias_north_N, 50.0);  // half the resolution
  EXPECT_NEAR(v.environment.bias_east_N, sent.bias_east_N, 50.0);
  EXPECT_NEAR(v.environment.bias_yaw_Nm, sent.bias_yaw_Nm, 500.0);
  // Three seconds without it and it is stale.
  rig.check_frames = false;
  for (int i = 0; i < 40; ++i) {
    (void)rig.panel.run_cycle(rig.now);
    rig.now += rig.cfg.period_ns;
  }
  EXPECT_FALSE(rig.panel.status().environment_valid);
}

TEST(DpNodeTest, EngageHoldAndStandbyThroughThePanel) {
  Rig rig;
  ASSERT_EQ(rig.init(), Status::kOk);
  rig.run(30);
  rig.engage_here();
  rig.run(20);
  EXPECT_EQ(rig.node.mode(), DpMode::kDynamicPositioning);
  EXPECT_EQ(rig.panel.status().status.mode, DpMode::kDynamicPositioning);
  EXPECT_EQ(rig.node.mode_counters().engage_accepted.value(), 1U);
  const DpNodeTelemetry& t = rig.node.telemetry();
  bool any_enabled = false;
  for (std::size_t k = 0; k < t.thruster_count; ++k) {
    any_enabled = any_enabled || t.thruster[k].enable;
    EXPECT_LE(std::fabs(t.thruster[k].demand_ratio), 1.0);
  }
  EXPECT_TRUE(any_enabled);
  // A setpoint move goes through the reference model: the reference starts where we are.
  rig.panel.request(ModeRequest::kNoChange, 20.0, 0.0, 0.5);
  rig.run(2);
  EXPECT_EQ(rig.node.counters().setpoints_accepted.value(), 2U);
  EXPECT_DOUBLE_EQ(t.setpoint_raw.x(), 20.0);
  EXPECT_LT(t.setpoint_ref.x(), 1.0);
  rig.run(300);
  EXPECT_GT(t.setpoint_ref.x(), 1.0);
  EXPECT_LT(t.setpoint_ref.x(), 20.0);
  EXPECT_GT(t.tau_cmd.x(), 0.0);  // pushes north
  rig.panel.request(ModeRequest::kStandby, 0.0, 0.0, 0.0);
  rig.run(3);
  EXPECT_EQ(rig.node.mode(), DpMode::kStandby);
  for (std::size_t k = 0; k < t.thruster_count; ++k) {
    EXPECT_FALSE(t.thruster[k].enable);
  }
  EXPECT_EQ(rig.panel.status().status.mode, DpMode::kStandby);
}

// Each row of the controller table runs in DpNode: engaged, it steers to a setpoint 20 m north
// without a controller fault, and the PID row's demand is its own (not the NMPC's).
TEST(DpNodeTest, RunsEveryRegisteredController) {
  std::array<dp::Vector3, kControllerCount> u_law{};
  for (std::size_t i = 0U; i < kControllerCount; ++i) {
    SCOPED_TRACE(kControllerTable[i].name);
    Rig rig;
    rig.cfg.controller_kind = static_cast<ControllerKind>(i);
    ASSERT_EQ(rig.init(), Status::kOk);
    EXPECT_EQ(rig.node.config().controller_kind, static_cast<ControllerKind>(i));
    rig.run(30);
    rig.engage_here();
    rig.run(20);
    ASSERT_EQ(rig.node.mode(), DpMode::kDynamicPositioning);
    const DpNodeTelemetry& t = rig.node.telemetry();
    rig.panel.request(ModeRequest::kNoChange, t.eta.x() + 20.0, t.eta.y(), t.eta.z());
    rig.run(300);
    EXPECT_EQ(rig.node.mode(), DpMode::kDynamicPositioning);
    EXPECT_EQ(rig.node.counters().controller_failures.value(), 0U);
    EXPECT_FALSE(rig.alarm(Alarm::kControllerFault));
    EXPECT_TRUE(t.tau_cmd.allFinite());
    EXPECT_GT(t.tau_cmd.x(), 0.0);  // pushes north
    EXPECT_FALSE(t.external_controller);
    u_law[i] = t.u_law;
  }
  const std::size_t pid = static_cast<std::size_t>(builtin_controller("pid"));
  const std::size_t nmpc = static_cast<std::size_t>(builtin_controller("nmpc_paper"));
  EXPECT_NE(u_law[pid], u_law[nmpc]);
}

TEST(DpNodeTest, FarSetpointIsRefusedAndTheOldOneKept) {
  Rig rig;
  ASSERT_EQ(rig.init(), Status::kOk);
  rig.run(30);
  rig.engage_here();
  rig.run(5);
  ASSERT_EQ(rig.node.mode(), DpMode::kDynamicPositioning);
  const double north0 = rig.node.telemetry().setpoint_raw.x();
  rig.panel.request(ModeRequest::kNoChange, 2000.0, 0.0, 0.5);  // > 500 m away
  rig.run(10);
  EXPECT_DOUBLE_EQ(rig.node.telemetry().setpoint_raw.x(), north0);
  EXPECT_TRUE(rig.alarm(Alarm::kSetpointRefused));
  EXPECT_EQ(rig.node.counters().setpoints_refused.value(), 1U);  // counted once, not per frame
  EXPECT_NE(rig.panel.status().status.active_alarms & alarm_bit(Alarm::kSetpointRefused), 0U);
  EXPECT_EQ(rig.node.mode(), DpMode::kDynamicPositioning);
  // An engage request with a far setpoint is refused too.
  rig.panel.request(ModeRequest::kStandby, 0.0, 0.0, 0.0);
  rig.run(5);
  rig.panel.request(ModeRequest::kDynamicPositioning, 0.0, 900.0, 0.5);
  rig.run(5);
  EXPECT_EQ(rig.node.mode(), DpMode::kStandby);
  EXPECT_TRUE(rig.alarm(Alarm::kEngageRefused));
  EXPECT_EQ(rig.node.counters().setpoints_refused.value(), 2U);
}

// Issue 16: dpfw echoes the setpoint it holds (DpSetpoint) and what it did with the last command
// (DpStatus.CommandEcho = that command's alive counter, CommandOutcome), so the panel knows its
// command was taken, and a refusal held from before is not mistaken for this one's.
TEST(DpNodeTest, SetpointAndCommandOutcomeAreEchoed) {
  Rig rig;
  ASSERT_EQ(rig.init(), Status::kOk);
  rig.run(30);
  rig.engage_here();
  rig.run(5);
  ASSERT_EQ(rig.node.mode(), DpMode::kDynamicPositioning);
  const DpNodeTelemetry& t = rig.node.telemetry();
  const op::DpStatusView& v = rig.panel.status();
  ASSERT_TRUE(v.echo_known);
  EXPECT_EQ(v.echo.outcome, CommandOutcome::kAccepted);         // the engage
  rig.panel.request(ModeRequest::kNoChange, 2000.0, 0.0, 0.5);  // refused: too far
  rig.run(5);
  EXPECT_EQ(v.echo.outcome, CommandOutcome::kRefusedTooFar);
  EXPECT_TRUE(rig.panel.sent_command(v.echo.freshness));  // the echo names our command
  EXPECT_FALSE(rig.panel.sent_command(v.echo.freshness + 100000U));
  EXPECT_TRUE(rig.alarm(Alarm::kSetpointRefused));
  // A setpoint 10 m north is accepted while the caution of the refusal is still held.
  const double n = t.eta.x() + 10.0;
  const double e = t.eta.y();
  rig.panel.request(ModeRequest::kNoChange, n, e, 0.5);
  rig.run(3);
  EXPECT_TRUE(rig.alarm(Alarm::kSetpointRefused));  // held 10 s: the old criterion said REFUSED
  EXPECT_EQ(v.echo.outcome, CommandOutcome::kAccepted);
  EXPECT_EQ(v.echo.mode, ModeRequest::kNoChange);
  EXPECT_TRUE(rig.panel.sent_command(v.echo.freshness));
  ASSERT_TRUE(v.setpoint_valid);
  EXPECT_NEAR(v.setpoint.north_m, n, 0.05);
  EXPECT_NEAR(v.setpoint.east_m, e, 0.05);
  EXPECT_NEAR(v.setpoint.heading_rad, 0.5, 1e-4);
  // In STANDBY a setpoint without the DP request is ignored, and said so.
  rig.panel.request(ModeRequest::kStandby, 0.0, 0.0, 0.0);
  rig.run(5);
  rig.panel.request(ModeRequest::kNoChange, n, e, 0.5);
  rig.run(5);
  EXPECT_EQ(v.echo.outcome, CommandOutcome::kIgnoredInStandby);
}

TEST(DpNodeTest, SetpointAtTheFrameLimitIsDecodedAndRefused) {
  Rig rig;
  ASSERT_EQ(rig.init(), Status::kOk);
  rig.run(30);
  rig.engage_here();
  rig.run(5);
  ASSERT_EQ(rig.node.mode(), DpMode::kDynamicPositioning);
  // 3276.7 m is the largest SetpointNorth (raw 32767 * 0.1, which is 3276.7000000000003).
  rig.panel.request(ModeRequest::kNoChange, 3276.7, 0.0, 0.5);
  rig.run(5);
  EXPECT_EQ(rig.node.decoder_counters().out_of_range.value(), 0U);
  EXPECT_EQ(rig.node.counters().setpoints_refused.value(), 1U);
  EXPECT_TRUE(rig.alarm(Alarm::kSetpointRefused));
}

TEST(DpNodeTest, EngageRefusedWithoutEstimate) {
  Rig rig;
  rig.player.gnss_on = false;
  ASSERT_EQ(rig.init(), Status::kOk);
  rig.run(10);
  EXPECT_TRUE(rig.alarm(Alarm::kEstimatorInvalid));
  rig.panel.request(ModeRequest::kDynamicPositioning, 0.0, 0.0, 0.5);
  rig.run(5);
  EXPECT_EQ(rig.node.mode(), DpMode::kStandby);
  EXPECT_GE(rig.node.mode_counters().engage_refused.value(), 1U);
  EXPECT_TRUE(rig.alarm(Alarm::kEngageRefused));
}

TEST(DpNodeTest, PositionLossGivesDeadReckoningAndDegradedThenRecovers) {
  Rig rig;
  ASSERT_EQ(rig.init(), Status::kOk);
  rig.run(30);
  rig.engage_here();
  rig.run(10);
  ASSERT_EQ(rig.node.mode(), DpMode::kDynamicPositioning);
  rig.player.gnss_on = false;
  rig.run(30);  // 3 s > 2 s timeout
  EXPECT_TRUE(rig.alarm(Alarm::kDeadReckoning));
  EXPECT_TRUE(rig.alarm(Alarm::kPositionRefLost));
  EXPECT_EQ(rig.node.mode(), DpMode::kDpDegraded);
  rig.player.gnss_on = true;
  rig.run(60);
  EXPECT_FALSE(rig.alarm(Alarm::kDeadReckoning));
  EXPECT_EQ(rig.node.mode(), DpMode::kDynamicPositioning);
  EXPECT_GE(rig.node.mode_counters().recoveries.value(), 1U);
}

TEST(DpNodeTest, HeadingLossIsDegraded) {
  Rig rig;
  ASSERT_EQ(rig.init(), Status::kOk);
  rig.run(30);
  rig.engage_here();
  rig.run(10);
  rig.player.gyro_on = false;
  rig.run(30);
  EXPECT_TRUE(rig.alarm(Alarm::kHeadingLost));
  EXPECT_EQ(rig.node.mode(), DpMode::kDpDegraded);
}

TEST(DpNodeTest, OperatorHeartbeatLossKeepsDp) {
  Rig rig;
  ASSERT_EQ(rig.init(), Status::kOk);
  rig.run(30);
  rig.engage_here();
  rig.run(10);
  rig.player.heartbeat_on = false;
  // The panel sends its own heartbeat as well: take the panel off the bus.
  rig.panel_node.set_state(hal::CanBusState::kDown);
  rig.run(50);
  EXPECT_TRUE(rig.alarm(Alarm::kOperatorHeartbeatLost));
  EXPECT_EQ(rig.node.mode(), DpMode::kDynamicPositioning);
}

TEST(DpNodeTest, ThrusterFaultRemovesTheUnit) {
  Rig rig;
  ASSERT_EQ(rig.init(), Status::kOk);
  rig.run(30);
  rig.engage_here();
  rig.run(10);
  rig.player.fault_thruster_3 = true;
  rig.run(3);
  const DpNodeTelemetry& t = rig.node.telemetry();
  EXPECT_TRUE(rig.alarm(Alarm::kThrusterFault));
  // The alert names its unit: thruster 3 only.
  EXPECT_EQ(t.alarm_units[static_cast<std::size_t>(Alarm::kThrusterFault)], 1U << 3U);
  EXPECT_EQ(t.alarm_units[static_cast<std::size_t>(Alarm::kSaturation)], 0U);
  EXPECT_FALSE(t.thruster_available[3]);
  EXPECT_FALSE(t.thruster[3].enable);
  EXPECT_EQ(t.thruster[3].demand_ratio, 0.0);
  EXPECT_EQ(rig.node.mode(), DpMode::kDpDegraded);
  rig.player.fault_thruster_3 = false;
  rig.run(3);
  EXPECT_TRUE(t.thruster_available[3]);
  EXPECT_EQ(rig.node.mode(), DpMode::kDynamicPositioning);
}

// Alert management end to end over the bus: a thruster fault is one alarm naming thruster 4
// (index 3) on DpAlertEvent, DpStatus says an alarm is unacknowledged, the panel's
// acknowledgement latches it as acknowledged, the repair returns it to normal; a fault that
// clears before the acknowledgement stays latched (rectified-unacknowledged) until it.
TEST(DpNodeTest, AlertsLatchOnTheBusUntilThePanelAcknowledges) {
  Rig rig;
  ASSERT_EQ(rig.init(), Status::kOk);
  rig.run(30);
  rig.engage_here();
  rig.run(50);  // start-up alerts settle; acknowledge what is there
  rig.panel.request_acknowledge(0U, 0U, true);
  rig.run(3);
  const std::size_t fault = alert_index(static_cast<std::size_t>(Alarm::kThrusterFault), 3U);
  const auto& view = rig.panel.alerts();
  ASSERT_FALSE(rig.panel.status().status.alarm_unacknowledged);
  const std::uint32_t sent_before = rig.node.counters().alert_events_sent.value();
  rig.player.fault_thruster_3 = true;
  rig.run(3);
  ASSERT_TRUE(view[fault].known);
  EXPECT_EQ(view[fault].last.state, AlertState::kActiveUnacknowledged);
  EXPECT_EQ(view[fault].last.priority, AlertPriority::kAlarm);
  EXPECT_EQ(view[fault].last.unit, 3U);
  EXPECT_TRUE(rig.panel.status().status.alarm_unacknowledged);
  // One fault, one alert: one raise of one alert (the mode change is no alert).
  EXPECT_EQ(rig.node.alerts().record(Alarm::kThrusterFault, 3U)->raises, 1U);
  for (std::size_t k = 0U; k < rig.cfg.allocator.thruster_count; ++k) {
    if (k != 3U) {
      EXPECT_EQ(rig.node.alerts().record(Alarm::kThrusterFault, k)->state, AlertState::kNormal);
    }
  }
  rig.panel.request_acknowledge(static_cast<std::uint8_t>(Alarm::kThrusterFault), 3U, false);
  rig.run(3);
  EXPECT_EQ(view[fault].last.state, AlertState::kActiveAcknowledged);
  EXPECT_FALSE(rig.panel.status().status.alarm_unacknowledged);
  // Standing alerts are repeated while no change is due.
  rig.run(20);
  EXPECT_GT(rig.node.counters().alert_repeats_sent.value(), 0U);
  rig.player.fault_thruster_3 = false;
  rig.run(3);
  EXPECT_EQ(view[fault].last.state, AlertState::kNormal);
  // Again, now repaired before anyone acknowledges: latched until the acknowledgement.
  rig.player.fault_thruster_3 = true;
  rig.run(3);
  rig.player.fault_thruster_3 = false;
  rig.run(30);
  EXPECT_EQ(view[fault].last.state, AlertState::kRectifiedUnacknowledged);
  EXPECT_TRUE(rig.panel.status().status.alarm_unacknowledged);
  EXPECT_FALSE(rig.alarm(Alarm::kThrusterFault));  // the level bit is the condition
  rig.panel.request_acknowledge(static_cast<std::uint8_t>(Alarm::kThrusterFault), 0xFFU, false);
  rig.run(3);
  EXPECT_EQ(view[fault].last.state, AlertState::kNormal);
  EXPECT_FALSE(rig.panel.status().status.alarm_unacknowledged);
  // raise, acknowledged, normal, raise, rectified, normal: six changes of this alert at least.
  EXPECT_GE(rig.node.counters().alert_events_sent.value() - sent_before, 6U);
  EXPECT_EQ(rig.node.alerts().record(Alarm::kThrusterFault, 3U)->raises, 2U);
  EXPECT_EQ(rig.node.counters().alert_events_lost.value(), 0U);
  EXPECT_EQ(rig.panel.counters().alert_unknown.value(), 0U);
  EXPECT_EQ(rig.panel.counters().acks_sent.value(), 3U);
  EXPECT_EQ(rig.node.alerts().counters().ack_unknown.value(), 0U);
}

// A drive that silently ignores its commands (Ready, no Fault) is found by the thruster
// monitor, stopped and kept out until the operator resets it; a unit still failing is caught
// again, a repaired one stays in.
TEST(DpNodeTest, ThrusterMismatchLatchesUntilTheOperatorResets) {
  Rig rig;
  ASSERT_EQ(rig.init(), Status::kOk);
  rig.run(30);
  rig.engage_here();
  rig.run(10);
  ASSERT_EQ(rig.node.mode(), DpMode::kDynamicPositioning);
  const DpNodeTelemetry& t = rig.node.telemetry();
  // 20 m to starboard: the tunnels push; bow tunnel 1 stays at zero whatever it is sent.
  rig.player.stuck_drive = 0;
  rig.panel.request(ModeRequest::kNoChange, t.eta.x(), t.eta.y() + 20.0, t.eta.z());
  int cycles = 0;
  while (!rig.alarm(Alarm::kThrusterMismatch) && cycles < 300) {
    rig.run(1);
    ++cycles;
  }
  ASSERT_TRUE(rig.alarm(Alarm::kThrusterMismatch)) << "not found in 30 s";
  // Measured 12.7 s: the reference model takes the command 1 % of rating away only slowly.
  EXPECT_LE(cycles, 200) << "found after " << cycles << " cycles";
  EXPECT_EQ(rig.node.thruster_monitor().cause(0), ThrusterMismatch::kFrozen);
  EXPECT_EQ(t.alarm_units[static_cast<std::size_t>(Alarm::kThrusterMismatch)], 1U);
  rig.run(1);
  EXPECT_FALSE(t.thruster_available[0]);
  EXPECT_FALSE(t.thruster[0].enable);  // the stop request
  EXPECT_EQ(t.thruster[0].demand_ratio, 0.0);
  EXPECT_TRUE(t.thruster_available[1]);
  EXPECT_EQ(rig.node.mode(), DpMode::kDpDegraded);
  // Latched: 30 s later still out.
  rig.run(300);
  EXPECT_TRUE(rig.alarm(Alarm::kThrusterMismatch));
  EXPECT_FALSE(t.thruster_available[0]);
  // Reset while still stuck: back in, then caught again.
  rig.panel.request_reset_thrusters();
  rig.run(3);
  EXPECT_FALSE(rig.alarm(Alarm::kThrusterMismatch));
  EXPECT_TRUE(t.thruster_available[0]);
  EXPECT_EQ(rig.node.counters().thruster_resets.value(), 1U);
  rig.run(100);
  EXPECT_TRUE(rig.alarm(Alarm::kThrusterMismatch));
  EXPECT_EQ(rig.node.thruster_monitor().counters().detections.value(), 2U);
  // Repaired, then reset: stays in.
  rig.player.stuck_drive = -1;
  rig.panel.request_reset_thrusters();
  rig.run(300);
  EXPECT_FALSE(rig.alarm(Alarm::kThrusterMismatch));
  EXPECT_TRUE(t.thruster_available[0]);
  EXPECT_EQ(rig.node.mode(), DpMode::kDynamicPositioning);
  EXPECT_EQ(rig.node.counters().thruster_resets.value(), 2U);
  EXPECT_EQ(rig.node.thruster_monitor().counters().detections.value(), 2U);
}

// After a restart: DP resumes at the persisted setpoint once the estimate is valid, with the
// alert; an operator's mode request cancels a pending resume; no valid estimate in time or a
// setpoint too far away: STANDBY with engage_refused.
TEST(DpNodeTest, ResumesAtThePersistedSetpointAfterARestart) {
  Rig rig;
  ASSERT_EQ(rig.init(), Status::kOk);
  const dp::Vector3 held{3.0, -2.0, 0.45};
  ASSERT_EQ(rig.node.request_resume(held, rig.now + 10 * kNsPerS), Status::kOk);
  rig.run(40);  // the observer's first estimate, then DP
  const DpNodeTelemetry& t = rig.node.telemetry();
  ASSERT_EQ(rig.node.mode(), DpMode::kDynamicPositioning);
  EXPECT_EQ(t.setpoint_raw, held);
  EXPECT_TRUE(rig.alarm(Alarm::kResumedAfterRestart));
  EXPECT_FALSE(rig.alarm(Alarm::kEngageRefused));
  rig.run(110);  // held setpoint_alarm_hold (10 s), then clear
  EXPECT_FALSE(rig.alarm(Alarm::kResumedAfterRestart));
  EXPECT_EQ(rig.node.mode(), DpMode::kDynamicPositioning);

  Rig late;
  ASSERT_EQ(late.init(), Status::kOk);
  late.player.gnss_on = false;  // no estimate before the resume gives up
  ASSERT_EQ(late.node.request_resume(held, late.now + 2 * kNsPerS), Status::kOk);
  late.run(40);
  late.player.gnss_on = true;
  late.run(40);
  EXPECT_EQ(late.node.mode(), DpMode::kStandby);
  EXPECT_TRUE(late.alarm(Alarm::kEngageRefused));

  Rig far;
  ASSERT_EQ(far.init(), Status::kOk);
  ASSERT_EQ(far.node.request_resume(dp::Vector3{5000.0, 0.0, 0.0}, far.now + 10 * kNsPerS),
            Status::kOk);
  far.run(40);
  EXPECT_EQ(far.node.mode(), DpMode::kStandby);
  EXPECT_TRUE(far.alarm(Alarm::kEngageRefused));

  Rig op;
  ASSERT_EQ(op.init(), Status::kOk);
  ASSERT_EQ(op.node.request_resume(held, op.now + 10 * kNsPerS), Status::kOk);
  op.panel.request(ModeRequest::kStandby, 0.0, 0.0, 0.0);  // the operator says STANDBY
  op.run(40);
  EXPECT_EQ(op.node.mode(), DpMode::kStandby);
  EXPECT_FALSE(op.alarm(Alarm::kResumedAfterRestart));
  EXPECT_EQ(op.node.request_resume(dp::Vector3{NAN, 0.0, 0.0}, op.now), Status::kInvalidArgument);

  // A thruster latched before the restart stays out until the operator's reset.
  Rig latched;
  ASSERT_EQ(latched.init(), Status::kOk);
  latched.node.restore_thruster_latches(0x4U);
  EXPECT_EQ(latched.node.thruster_latches(), 0x4U);
  ASSERT_EQ(latched.node.request_resume(held, latched.now + 10 * kNsPerS), Status::kOk);
  latched.run(40);
  EXPECT_EQ(latched.node.mode(), DpMode::kDpDegraded);
  EXPECT_FALSE(latched.node.telemetry().thruster_available[2]);
  EXPECT_TRUE(latched.alarm(Alarm::kThrusterMismatch));
  EXPECT_EQ(latched.node.thruster_monitor().cause(2), ThrusterMismatch::kRestored);
  latched.panel.request_reset_thrusters();
  latched.run(5);
  EXPECT_EQ(latched.node.thruster_latches(), 0U);
  EXPECT_TRUE(latched.node.telemetry().thruster_available[2]);
}

// Repeated overruns of the control period raise cycle_overruns; scattered ones do not.
TEST(DpNodeTest, RepeatedOverrunsRaiseTheirAlarm) {
  Rig rig;
  ASSERT_EQ(rig.init(), Status::kOk);
  rig.run(10);
  auto overruns = [&](std::uint32_t n) {
    CycleStatsReport cs{};
    cs.overruns = n;
    rig.node.set_cycle_stats(cs);
  };
  // One every 7 s: never three within 10 s.
  for (std::uint32_t n = 1; n <= 3; ++n) {
    overruns(n);
    rig.run(70);
    EXPECT_FALSE(rig.alarm(Alarm::kCycleOverruns)) << n;
  }
  // 11 s after the third, three more within 2 s: raised, then held 10 s after the last.
  rig.run(40);
  overruns(4);
  rig.run(10);
  overruns(5);
  rig.run(10);
  EXPECT_FALSE(rig.alarm(Alarm::kCycleOverruns));
  overruns(6);
  rig.run(1);
  EXPECT_TRUE(rig.alarm(Alarm::kCycleOverruns));
  rig.run(95);
  EXPECT_TRUE(rig.alarm(Alarm::kCycleOverruns));
  rig.run(10);
  EXPECT_FALSE(rig.alarm(Alarm::kCycleOverruns));
  EXPECT_EQ(rig.node.alarm_raises(Alarm::kCycleOverruns).value(), 1U);
}

// A stall (dpfw stopped for 10 s, hil.closed_loop_hang) is one overrun and 99 skipped periods:
// that is the loop's timing lost, raised as cycle_overruns; one overrun that skipped one period
// is not.
TEST(DpNodeTest, AStallOfManyPeriodsRaisesTheOverrunAlarm) {
  Rig rig;
  ASSERT_EQ(rig.init(), Status::kOk);
  rig.run(10);
  CycleStatsReport cs{};
  cs.overruns = 1U;
  cs.slips = 1U;
  rig.node.set_cycle_stats(cs);
  rig.run(1);
  EXPECT_FALSE(rig.alarm(Alarm::kCycleOverruns));
  rig.run(120);
  cs.overruns = 2U;
  cs.slips = 100U;
  rig.node.set_cycle_stats(cs);
  rig.run(1);
  EXPECT_TRUE(rig.alarm(Alarm::kCycleOverruns));
}

TEST(DpNodeTest, AllFeedbackLostFallsToStandbyAfterGrace) {
  Rig rig;
  ASSERT_EQ(rig.init(), Status::kOk);
  rig.run(30);
  rig.engage_here();
  rig.run(10);
  rig.player.feedback_on = false;
  rig.run(12);  // E2E timeout 0.5 s, feedback timeout 1 s
  EXPECT_TRUE(rig.alarm(Alarm::kThrusterFeedbackLost));
  EXPECT_EQ(rig.node.mode(), DpMode::kDpDegraded);
  rig.run(25);  // + 2 s grace
  EXPECT_EQ(rig.node.mode(), DpMode::kStandby);
  EXPECT_GE(rig.node.mode_counters().auto_standby.value(), 1U);
}

TEST(DpNodeTest, ControlBusDownIsDegradedAndRecovers) {
  Rig rig;
  ASSERT_EQ(rig.init(), Status::kOk);
  rig.run(30);
  rig.engage_here();
  rig.run(10);
  rig.fw_control.set_state(hal::CanBusState::kDown);
  rig.run(50);  // 5 s: longer than every feedback timeout and the grace
  EXPECT_TRUE(rig.alarm(Alarm::kControlBusDown));
  EXPECT_EQ(rig.node.mode(), DpMode::kDpDegraded);
  rig.fw_control.set_state(hal::CanBusState::kActive);
  rig.run(10);
  EXPECT_EQ(rig.node.mode(), DpMode::kDynamicPositioning);
  // The alarm's off-delay (alarm_hold_bus_down_s, 2 s): a bus that comes and goes is one alert.
  EXPECT_TRUE(rig.alarm(Alarm::kControlBusDown));
  rig.run(11);
  EXPECT_FALSE(rig.alarm(Alarm::kControlBusDown));
}

// dpfw's CAN controller on its way to bus-off passes error passive for a few frames: that is
// the bus-off's alert (control_bus_down), not a warning of its own. An error passive that stays
// is one after alarm_delay_bus_error_passive_s (1 s; issue 13).
TEST(DpNodeTest, ErrorPassiveOnItsWayToBusOffIsTheBusOffsAlert) {
  Rig rig;
  ASSERT_EQ(rig.init(), Status::kOk);
  rig.run(30);
  rig.engage_here();
  rig.run(10);
  rig.fw_control.set_state(hal::CanBusState::kErrorPassive);
  rig.run(2);  // 0.2 s
  EXPECT_FALSE(rig.alarm(Alarm::kControlBusErrorPassive));
  rig.fw_control.set_state(hal::CanBusState::kBusOff);
  rig.run(20);
  EXPECT_TRUE(rig.alarm(Alarm::kControlBusDown));
  EXPECT_FALSE(rig.alarm(Alarm::kControlBusErrorPassive));
  EXPECT_EQ(rig.node.mode(), DpMode::kDpDegraded);
  rig.fw_control.set_state(hal::CanBusState::kActive);  // the driver's restart
  rig.run(40);
  EXPECT_FALSE(rig.alarm(Alarm::kControlBusDown));
  EXPECT_EQ(rig.node.mode(), DpMode::kDynamicPositioning);
  // Error passive that stays: the warning after its on-delay, gone with the condition.
  rig.fw_sensor.set_state(hal::CanBusState::kErrorPassive);
  rig.run(9);
  EXPECT_FALSE(rig.alarm(Alarm::kSensorBusErrorPassive));
  rig.run(3);
  EXPECT_TRUE(rig.alarm(Alarm::kSensorBusErrorPassive));
  EXPECT_FALSE(rig.alarm(Alarm::kSensorBusDown));
  EXPECT_EQ(rig.node.mode(), DpMode::kDynamicPositioning);
  rig.fw_sensor.set_state(hal::CanBusState::kActive);
  rig.run(1);
  EXPECT_FALSE(rig.alarm(Alarm::kSensorBusErrorPassive));
}

TEST(DpNodeTest, SensorBusDownRaisesItsAlarm) {
  Rig rig;
  ASSERT_EQ(rig.init(), Status::kOk);
  rig.run(30);
  rig.engage_here();
  rig.run(10);
  rig.fw_sensor.set_state(hal::CanBusState::kDown);
  rig.run(30);
  EXPECT_TRUE(rig.alarm(Alarm::kSensorBusDown));
  EXPECT_TRUE(rig.alarm(Alarm::kDeadReckoning));
  EXPECT_EQ(rig.node.mode(), DpMode::kDpDegraded);
  rig.fw_sensor.set_state(hal::CanBusState::kActive);
  rig.run(60);
  EXPECT_FALSE(rig.alarm(Alarm::kSensorBusDown));
  EXPECT_EQ(rig.node.mode(), DpMode::kDynamicPositioning);
}

class CountingController final : public control::Controller {
 public:
  int steps{0};
  Status step(const control::ControllerInput&, double,
              control::ControllerOutput& out) noexcept override {
    ++steps;
    out = control::ControllerOutput{};
    out.tau = dp::Vector3{1.0e5, 0.0, 0.0};
    return Status::kOk;
  }
};

TEST(DpNodeTest, ExternalControllerAndComputeClock) {
  Rig rig;
  hal::ManualClock clock;
  rig.cfg.compute_clock = &clock;
  ASSERT_EQ(rig.init(), Status::kOk);
  CountingController ext;
  rig.node.set_external_controller(&ext);
  rig.run(30);
  rig.engage_here();
  rig.run(10);
  EXPECT_GT(ext.steps, 5);
  EXPECT_TRUE(rig.node.telemetry().external_controller);
  EXPECT_NEAR(rig.node.telemetry().tau_cmd.x(), 1.0e5, 1e-6);
  EXPECT_EQ(rig.node.telemetry().controller_compute_ns, 0);  // manual clock does not move
  rig.node.set_external_controller(nullptr);
  const int before = ext.steps;
  rig.run(3);
  EXPECT_EQ(ext.steps, before);
  EXPECT_FALSE(rig.node.telemetry().external_controller);
}

TEST(DpNodeTest, TenThousandCyclesWithoutHeapOrNaN) {
  Rig rig;
  ASSERT_EQ(rig.init(), Status::kOk);
  rig.run(30);
  rig.engage_here();
  rig.run(10);
  rig.panel.request(ModeRequest::kNoChange, 10.0, -5.0, 0.8);
  test::AllocationWindow window;
  for (int i = 0; i < 10000; ++i) {
    rig.cycle();
    const DpNodeTelemetry& t = rig.node.telemetry();
    ASSERT_TRUE(t.eta.allFinite() && t.nu.allFinite() && t.tau_cmd.allFinite() &&
                t.tau_allocated.allFinite())
        << "cycle " << i;
  }
  EXPECT_EQ(window.allocations(), 0U);
  EXPECT_EQ(rig.non_finite_signals, 0U);
  EXPECT_GT(rig.frames_checked, 10000U * 12U);
  EXPECT_EQ(rig.node.encoder_counters().non_finite.value(), 0U);
  EXPECT_NE(rig.node.mode(), DpMode::kStandby);
  // The player is a vessel at rest (no plant): the setpoint was taken, the vessel did not move.
  EXPECT_DOUBLE_EQ(rig.node.telemetry().setpoint_raw.x(), 10.0);
  EXPECT_NEAR(rig.node.telemetry().eta.x(), 0.0, 0.5);
}

}  // namespace
}  // namespace dp::app
