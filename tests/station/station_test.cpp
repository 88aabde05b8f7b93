// Station (dp-station's model of the bus) against the real DpNode on MemoryBus with the frame
// player: each operator command is sent signed and followed until dpfw's echo confirms or
// refuses it, the station refuses what it must not send, and the trail and trends keep time.
#include "sim_host/station/station.hpp"

#include <gtest/gtest.h>

#include <string>

#include "firmware/app/alarms.hpp"
#include "firmware/app/dp_node.hpp"
#include "firmware/vessel/default_vessel.hpp"
#include "hal/can/memory_bus.hpp"
#include "tests/unit/app/frame_player.hpp"
#include "tests/unit/app/test_keys.hpp"

namespace dp::station {
namespace {

using Segment = hal::MemoryBusSegment<4, 512>;
using Node = Segment::Node;

VesselView paper_ship() {
  return load_vessel_view(std::string(DP_SOURCE_DIR) + "/firmware/config/vessels/paper_ship_76m");
}

struct Rig {
  Segment sensor_seg;
  Segment control_seg;
  Node fw_sensor;
  Node fw_control;
  Node player_sensor;
  Node player_control;
  Node station_node;
  test::FramePlayer player;
  app::DpNode node;
  app::DpNodeConfig cfg;
  std::unique_ptr<Station> station;
  TimeNs now{0};
  bool dpfw_running{true};

  explicit Rig(bool with_key = true, StationConfig sc = {}) {
    EXPECT_EQ(sensor_seg.attach(fw_sensor), Status::kOk);
    EXPECT_EQ(sensor_seg.attach(player_sensor), Status::kOk);
    EXPECT_EQ(control_seg.attach(fw_control), Status::kOk);
    EXPECT_EQ(control_seg.attach(player_control), Status::kOk);
    EXPECT_EQ(control_seg.attach(station_node), Status::kOk);
    EXPECT_EQ(vessel::default_vessel_node_config(cfg), Status::kOk);
    test::use_test_keys(cfg);
    player.heartbeat_on = false;  // the station is the operator panel: its heartbeat
    player.set_layout(cfg.allocator);
    EXPECT_EQ(node.init(cfg, fw_sensor, fw_control), Status::kOk);
    op::OperatorPanelConfig pc{};
    if (with_key) {
      pc.operator_key = test::test_operator_key();
    }
    station = std::make_unique<Station>(station_node, pc, paper_ship(), sc, "mem0", false);
    EXPECT_EQ(station->init(), Status::kOk);
  }

  void cycle() {
    (void)player.play_sensors(player_sensor, now);
    (void)player.play_control(player_control, now, cfg.allocator.thruster_count);
    (void)station->run_cycle(now);
    sensor_seg.deliver(now);
    control_seg.deliver(now);
    if (dpfw_running) {
      ASSERT_EQ(node.run_cycle(now), Status::kOk);
    }
    control_seg.deliver(now);
    sensor_seg.deliver(now);
    hal::CanRxFrame rx{};
    while (player_control.receive(rx) == Status::kOk) {
      player.on_control_frame(rx);
    }
    while (player_sensor.receive(rx) == Status::kOk) {
    }
    now += cfg.period_ns;
  }
  void run(int n) {
    for (int i = 0; i < n; ++i) {
      cycle();
    }
  }
  // Runs until the command is no longer pending (at most 20 s); its record as JSON.
  nlohmann::json settle(std::uint32_t id) {
    for (int i = 0; i < 200; ++i) {
      cycle();
      const nlohmann::json live = station->live_json(now);
      for (const auto& c : live["commands"]) {
        if (c["id"] == id && c["state"] != "pending") {
          return c;
        }
      }
    }
    ADD_FAILURE() << "command " << id << " still pending: " << station->live_json(now).dump();
    return {};
  }
  SubmitResult submit(CommandAction a, double n = 0.0, double e = 0.0, double h = 0.0) {
    CommandRequest c;
    c.action = a;
    c.north_m = n;
    c.east_m = e;
    c.heading_deg = h;
    return station->submit(c, "alice", now);
  }
};

TEST(StationTest, CommandsAreConfirmedOrRefusedByDpfwsEcho) {
  Rig rig;
  rig.run(30);
  nlohmann::json live = rig.station->live_json(rig.now);
  ASSERT_TRUE(live["estimate"]["valid"].get<bool>());
  EXPECT_EQ(live["status"]["mode"], "STANDBY");
  EXPECT_TRUE(live["dpfw"]["alive"].get<bool>());
  EXPECT_EQ(live["thrusters"].size(), 7U);

  // Engage: at the present estimate, confirmed when DpStatus says DP.
  SubmitResult r = rig.submit(CommandAction::kEngage);
  ASSERT_TRUE(r.sent) << r.message;
  EXPECT_EQ(r.http_status, 202);
  nlohmann::json c = rig.settle(r.id);
  EXPECT_EQ(c["state"], "confirmed") << c.dump();
  EXPECT_EQ(c["user"], "alice");
  EXPECT_EQ(rig.node.mode(), app::DpMode::kDynamicPositioning);

  // A setpoint 10 m north: confirmed when dpfw echoes our command and holds it.
  const double n0 = rig.node.telemetry().eta.x();
  const double e0 = rig.node.telemetry().eta.y();
  r = rig.submit(CommandAction::kSetpoint, n0 + 10.0, e0, 40.0);
  ASSERT_TRUE(r.sent) << r.message;
  c = rig.settle(r.id);
  EXPECT_EQ(c["state"], "confirmed") << c.dump();
  EXPECT_NE(c["detail"].get<std::string>().find("dpfw holds"), std::string::npos);
  live = rig.station->live_json(rig.now);
  EXPECT_NEAR(live["setpoint"]["north_m"].get<double>(), n0 + 10.0, 0.06);
  EXPECT_NEAR(live["setpoint"]["heading_deg"].get<double>(), 40.0, 0.02);

  // An offset is from the present estimate.
  const double n1 = rig.station->panel().status().estimate.north_m;
  r = rig.submit(CommandAction::kOffset, -5.0, 2.0, 0.0);
  ASSERT_TRUE(r.sent) << r.message;
  c = rig.settle(r.id);
  EXPECT_EQ(c["state"], "confirmed") << c.dump();
  EXPECT_NEAR(rig.station->panel().status().setpoint.north_m, n1 - 5.0, 0.2);

  // Too far (dpfw's setpoint_max_distance_m): refused by dpfw, with its reason.
  r = rig.submit(CommandAction::kSetpoint, n0 + 2000.0, e0, 0.0);
  ASSERT_TRUE(r.sent) << r.message;
  c = rig.settle(r.id);
  EXPECT_EQ(c["state"], "refused") << c.dump();
  EXPECT_EQ(c["detail"], "refused: setpoint too far from the estimate");

  // Standby, then a setpoint in STANDBY is refused as dpfw says.
  r = rig.submit(CommandAction::kStandby);
  c = rig.settle(r.id);
  EXPECT_EQ(c["state"], "confirmed") << c.dump();
  EXPECT_EQ(rig.node.mode(), app::DpMode::kStandby);
  r = rig.submit(CommandAction::kSetpoint, n0, e0, 0.0);
  c = rig.settle(r.id);
  EXPECT_EQ(c["state"], "refused") << c.dump();
  EXPECT_EQ(c["detail"], "ignored: a setpoint in STANDBY needs the DP request");

  const StationCounters& k = rig.station->counters();
  EXPECT_EQ(k.commands_confirmed, 4U);
  EXPECT_EQ(k.commands_refused_by_dpfw, 2U);
  EXPECT_EQ(k.commands_refused_by_station, 0U);
}

TEST(StationTest, AnAlertRaisedByAFaultIsAcknowledged) {
  Rig rig;
  rig.run(30);
  ASSERT_TRUE(rig.submit(CommandAction::kEngage).sent);
  rig.run(20);
  rig.player.fault_thruster_3 = true;
  nlohmann::json alert;
  for (int i = 0; i < 100 && alert.is_null(); ++i) {
    rig.cycle();
    const nlohmann::json live = rig.station->live_json(rig.now);
    for (const auto& a : live["alerts"]) {
      if (a["state"] == "active, unacknowledged" && a["priority"] != "caution") {
        alert = a;
      }
    }
  }
  ASSERT_FALSE(alert.is_null()) << "no alert after a thruster fault";
  CommandRequest ack;
  ack.action = CommandAction::kAck;
  ack.alarm_bit = alert["bit"].get<std::uint8_t>();
  ack.unit = alert["unit"].is_null() ? 0xFFU : alert["unit"].get<std::uint8_t>();
  const SubmitResult r = rig.station->submit(ack, "alice", rig.now);
  ASSERT_TRUE(r.sent) << r.message;
  const nlohmann::json c = rig.settle(r.id);
  EXPECT_EQ(c["state"], "confirmed") << alert.dump() << " " << c.dump();
  bool still = false;
  const nlohmann::json live = rig.station->live_json(rig.now);
  for (const auto& a : live["alerts"]) {
    still = still || (a["bit"] == alert["bit"] && a["unit"] == alert["unit"] &&
                      a["state"] == "active, unacknowledged");
  }
  EXPECT_FALSE(still);
}

TEST(StationTest, WhatMustNotBeSentIsRefusedAndCounted) {
  Rig viewer(false);
  viewer.run(20);
  SubmitResult r = viewer.submit(CommandAction::kEngage);
  EXPECT_FALSE(r.sent);
  EXPECT_EQ(r.http_status, 403);
  EXPECT_EQ(viewer.station->panel().counters().commands_sent.value(), 0U);

  Rig rig;
  r = rig.submit(CommandAction::kEngage);  // nothing from dpfw yet
  EXPECT_EQ(r.http_status, 409);
  EXPECT_NE(r.message.find("no estimate"), std::string::npos);
  rig.run(30);
  r = rig.submit(CommandAction::kSetpoint, 4000.0, 0.0, 0.0);
  EXPECT_EQ(r.http_status, 400);
  EXPECT_NE(r.message.find("outside the frame"), std::string::npos);
  r = rig.submit(CommandAction::kSetpoint, std::nan(""), 0.0, 0.0);
  EXPECT_EQ(r.http_status, 400);
  CommandRequest bad_ack;
  bad_ack.action = CommandAction::kAck;
  bad_ack.alarm_bit = 40U;
  EXPECT_EQ(rig.station->submit(bad_ack, "alice", rig.now).http_status, 400);
  EXPECT_EQ(rig.station->counters().commands_refused_by_station, 4U);

  // A second request before the first was confirmed replaces it (the panel sends the latest).
  ASSERT_TRUE(rig.submit(CommandAction::kEngage).sent);
  const SubmitResult second = rig.submit(CommandAction::kStandby);
  ASSERT_TRUE(second.sent);
  rig.run(1);
  EXPECT_EQ(rig.station->live_json(rig.now)["commands"][1]["state"], "superseded");

  // dpfw gone: a command is "not confirmed" after the timeout, never confirmed.
  rig.run(20);
  rig.dpfw_running = false;
  const SubmitResult lost = rig.submit(CommandAction::kStandby);
  ASSERT_TRUE(lost.sent);
  const nlohmann::json c = rig.settle(lost.id);
  EXPECT_EQ(c["state"], "not confirmed") << c.dump();
  EXPECT_EQ(rig.station->counters().commands_no_echo, 1U);
}

TEST(StationTest, AReplayStationCannotCommand) {
  hal::MemoryBusSegment<1, 8> seg;
  hal::MemoryBusSegment<1, 8>::Node n;
  ASSERT_EQ(seg.attach(n), Status::kOk);
  op::OperatorPanelConfig pc{};
  pc.operator_key = test::test_operator_key();
  Station s(n, pc, paper_ship(), {}, "log", true);
  ASSERT_EQ(s.init(), Status::kOk);
  CommandRequest c;
  const SubmitResult r = s.submit(c, "alice", 0);
  EXPECT_FALSE(r.sent);
  EXPECT_EQ(r.http_status, 409);
  EXPECT_FALSE(s.can_command());
}

TEST(StationTest, TrailAndTrendsKeepTheirWindow) {
  StationConfig sc;
  sc.trail_ns = 20 * kNsPerS;
  sc.trend_ns = 30 * kNsPerS;
  Rig rig(true, sc);
  rig.run(600);  // 60 s at 10 Hz
  const nlohmann::json h = rig.station->history_json();
  const auto& trail = h["trail"];
  ASSERT_GE(trail.size(), 20U);
  EXPECT_LE(trail.size(), 21U);
  EXPECT_LE(trail.back()[0].get<double>() - trail.front()[0].get<double>(), 20.0 + 1e-9);
  for (std::size_t i = 1; i < trail.size(); ++i) {
    EXPECT_NEAR(trail[i][0].get<double>() - trail[i - 1][0].get<double>(), 1.0, 0.11);
  }
  EXPECT_LE(h["trends"]["time_s"].size(), 31U);
  EXPECT_GE(h["trends"]["time_s"].size(), 30U);
  // No setpoint in STANDBY before engaging: no error to trend (null), thrust is a number.
  EXPECT_TRUE(h["trends"]["surge_kN"].back().is_number());
}

}  // namespace
}  // namespace dp::station
