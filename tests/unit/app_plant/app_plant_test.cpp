// The firmware's DpNode in-process against PlantNode + the 6-DOF plant over two in-memory buses
// with a manual clock (lock-step SIL at 10 Hz), engaged in DP through the OperatorPanel:
// - 10 000 cycles of station keeping in the paper's environment condition 2: zero heap
//   allocations inside DpNode::run_cycle, no NaN in any frame on either bus, and the vessel
//   holds its position;
// - the paper's move (0, 0, 0 deg) -> (100 m, 100 m, 30 deg) in condition 2: reaches the target
//   and holds it within 1 m and 1 deg.
// Diagnostics: DP_APP_PLANT_TRACE=1 prints the loop every 5 s; DP_APP_PLANT_DELAY=1 applies the
// commands one period later (PlantNode kStepThenApply: the worst case of HIL's bus timing);
// DP_APP_PLANT_HIL_TIMING=1 runs the plant at 20 Hz with the firmware 30 ms after its tick and
// kStepThenApply, the schedule of the HIL run without its jitter.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <numbers>
#include <string>

#include "firmware/app/dp_node.hpp"
#include "firmware/operator/operator_panel.hpp"
#include "firmware/protocol/message_spec.hpp"
#include "firmware/protocol/signal_codec.hpp"
#include "firmware/vessel/default_vessel.hpp"
#include "hal/can/memory_bus.hpp"
#include "hal/time/manual_clock.hpp"
#include "sim_host/can_node/plant_node.hpp"
#include "sim_host/plant/scenario/scenario.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/unit/app/test_keys.hpp"

namespace {

using dp::kNsPerMs;
using dp::Status;
using dp::TimeNs;

using Segment = dp::hal::MemoryBusSegment<4, 512>;
using Node = Segment::Node;

struct ClosedLoop {
  dp::plant::Scenario scenario;
  std::unique_ptr<dp::plant::Plant> plant;
  Segment sensor_seg;
  Segment control_seg;
  Node plant_sensor, plant_control, fw_sensor, fw_control, panel_node, sensor_monitor,
      control_monitor;
  std::unique_ptr<dp::sim::PlantNode> plant_node;
  dp::app::DpNodeConfig cfg;
  dp::app::DpNode dp_node;
  dp::op::OperatorPanel panel;
  dp::hal::ManualClock clock{0};

  std::size_t frames_checked{0};
  std::size_t non_finite{0};
  std::size_t unknown_frames{0};
  std::size_t run_cycle_allocations{0};
  std::size_t run_cycle_failures{0};
  bool hil_timing{std::getenv("DP_APP_PLANT_HIL_TIMING") != nullptr};
  TimeNs hil_phase_ns{30 * kNsPerMs};

  ClosedLoop(const char* scenario_file, double gnss_rate_hz, bool raw_step = false) {
    auto r =
        dp::plant::load_scenario(std::string(DP_PLANT_DATA_DIR) + "/scenarios/" + scenario_file);
    if (!r) {
      ADD_FAILURE() << r.error().message();
      return;
    }
    scenario = std::move(r).value();
    if (gnss_rate_hz > 0.0) {
      for (auto& g : scenario.plant.sensors.gnss) g.rate_hz = gnss_rate_hz;
    }
    plant = std::make_unique<dp::plant::Plant>(scenario.plant);
    EXPECT_EQ(sensor_seg.attach(plant_sensor), Status::kOk);
    EXPECT_EQ(sensor_seg.attach(fw_sensor), Status::kOk);
    EXPECT_EQ(sensor_seg.attach(sensor_monitor), Status::kOk);
    EXPECT_EQ(control_seg.attach(plant_control), Status::kOk);
    EXPECT_EQ(control_seg.attach(fw_control), Status::kOk);
    EXPECT_EQ(control_seg.attach(panel_node), Status::kOk);
    EXPECT_EQ(control_seg.attach(control_monitor), Status::kOk);
    dp::sim::PlantNodeConfig pcfg{};
    pcfg.dpfw_key = dp::test::test_dpfw_key();
    if (std::getenv("DP_APP_PLANT_DELAY") != nullptr || hil_timing) {
      pcfg.command_timing = dp::sim::CommandTiming::kStepThenApply;
    }
    plant_node = std::make_unique<dp::sim::PlantNode>(*plant, pcfg, plant_sensor, plant_control);
    EXPECT_EQ(dp::vessel::default_vessel_node_config(cfg), Status::kOk);
    dp::test::use_test_keys(cfg);
    cfg.setpoint.raw_step = raw_step;
    // Bus thruster k == allocator k == plant k (contract): the counts must agree.
    EXPECT_EQ(cfg.allocator.thruster_count, plant->thruster_count());
    EXPECT_EQ(dp_node.init(cfg, fw_sensor, fw_control), Status::kOk);
    dp::op::OperatorPanelConfig pc{};
    pc.operator_key = dp::test::test_operator_key();
    EXPECT_EQ(panel.init(panel_node, pc), Status::kOk);
  }

  void check_frames(Node& monitor) {
    dp::hal::CanRxFrame rx{};
    while (monitor.receive(rx) == Status::kOk) {
      const dp::protocol::MessageSpec* m =
          dp::protocol::match_frame(rx.frame.id, rx.frame.extended);
      if (m == nullptr) {
        ++unknown_frames;
        continue;
      }
      ++frames_checked;
      for (const dp::protocol::SignalSpec& s : m->signals) {
        if (!std::isfinite(dp::protocol::decode(s, rx.frame.data).value)) ++non_finite;
      }
    }
  }

  // One 100 ms cycle at the clock's time: plant (reads the last cycle's commands, steps,
  // publishes), operator panel, DpNode, then the clock moves on.
  void cycle() {
    const TimeNs now = clock.now_ns();
    control_seg.deliver(now);
    plant_node->advance_to(now);
    sensor_seg.deliver(now);
    control_seg.deliver(now);
    (void)panel.run_cycle(now);
    control_seg.deliver(now);
    // HIL-like schedule (diagnostic): the plant ticks at 20 Hz, the firmware runs between its
    // ticks, commands apply from the next plant tick.
    const TimeNs fw_now = hil_timing ? now + hil_phase_ns : now;
    Status st = Status::kOk;
    {
      const dp::test::AllocationWindow window;
      st = dp_node.run_cycle(fw_now);
      run_cycle_allocations += window.allocations();
    }
    if (st != Status::kOk) ++run_cycle_failures;
    control_seg.deliver(fw_now);
    if (hil_timing) {
      plant_node->advance_to(now + cfg.period_ns / 2);
      sensor_seg.deliver(now + cfg.period_ns / 2);
      control_seg.deliver(now + cfg.period_ns / 2);
    }
    check_frames(sensor_monitor);
    check_frames(control_monitor);
    (void)clock.advance(cfg.period_ns);
  }

  [[nodiscard]] double position_error(double north, double east) const {
    const auto& eta = plant->truth().eta;
    return std::hypot(eta[0] - north, eta[1] - east);
  }
  [[nodiscard]] double heading_error(double psi) const {
    return std::abs(dp::wrap_to_pi(plant->truth().eta[5] - psi));
  }
};

// The firmware's estimator is tuned for position fixes at 10 Hz (firmware/config/
// paper_ship_76m/estimation.json: frozen-value and variance windows "at 10 Hz"), the NMEA 2000
// rate of PGN 129025 that sim_host/data/sensors/paper_ship_sensors.json cites; that file's
// receivers run at 1 Hz (tested too, below).
constexpr double kGnssRateHz = 10.0;

// Warm-up in STANDBY until the estimate is valid, then the operator engages DP.
void engage(ClosedLoop& loop, double north, double east, double psi) {
  for (int i = 0; i < 50; ++i) loop.cycle();  // 5 s: GNSS at 1 Hz, observer initialised
  loop.panel.request(dp::app::ModeRequest::kDynamicPositioning, north, east, psi);
  for (int i = 0; i < 10; ++i) loop.cycle();
  ASSERT_EQ(loop.dp_node.mode(), dp::app::DpMode::kDynamicPositioning)
      << "alarms 0x" << std::hex << loop.dp_node.telemetry().active_alarms;
  ASSERT_TRUE(loop.panel.status().status_valid);
  EXPECT_EQ(loop.panel.status().status.mode, dp::app::DpMode::kDynamicPositioning);
}

TEST(AppPlantTest, StationKeeping10000CyclesNoHeapNoNanHoldsPosition) {
  ClosedLoop loop("paper_condition2_calm.toml", kGnssRateHz);
  ASSERT_NE(loop.plant, nullptr);
  engage(loop, 0.0, 0.0, 0.0);
  double max_pos = 0.0, max_psi = 0.0, sum_pos2 = 0.0;
  std::size_t n = 0;
  for (int i = 60; i < 10000; ++i) {
    loop.cycle();
    if (std::getenv("DP_APP_PLANT_TRACE") != nullptr && i % 50 == 0) {
      const auto& t = loop.dp_node.telemetry();
      const auto& eta = loop.plant->truth().eta;
      std::cout << i / 10 << " s mode " << int(t.mode) << " alarms 0x" << std::hex
                << t.active_alarms << std::dec << " truth " << eta[0] << " " << eta[1] << " "
                << eta[5] / dp::kRadPerDeg << " est " << t.eta.transpose() << " tau_cmd "
                << t.tau_cmd.transpose() << " tau_alloc " << t.tau_allocated.transpose()
                << " plant tau " << loop.plant->truth().tau_thrusters_N.transpose() << "\n";
    }
    if (i >= 600) {  // after 60 s: settled
      const double e = loop.position_error(0.0, 0.0);
      max_pos = std::max(max_pos, e);
      max_psi = std::max(max_psi, loop.heading_error(0.0));
      sum_pos2 += e * e;
      ++n;
    }
    if (!loop.plant_node->plant_error().empty()) break;
  }
  const double rms = std::sqrt(sum_pos2 / static_cast<double>(n));
  std::cout << "station keeping, condition 2, 940 s in DP: position error RMS " << rms << " m, max "
            << max_pos << " m; heading error max " << max_psi / dp::kRadPerDeg << " deg; "
            << loop.frames_checked << " frames checked\n";
  EXPECT_TRUE(loop.plant_node->plant_error().empty()) << loop.plant_node->plant_error();
  EXPECT_EQ(loop.run_cycle_allocations, 0U);
  EXPECT_EQ(loop.run_cycle_failures, 0U);
  EXPECT_EQ(loop.non_finite, 0U);
  EXPECT_EQ(loop.unknown_frames, 0U);
  EXPECT_GT(loop.frames_checked, 10000U * 10U);
  EXPECT_EQ(loop.dp_node.mode(), dp::app::DpMode::kDynamicPositioning);
  // Stated bound: within 2 m and 1 deg of the setpoint over the whole hold (condition 2).
  EXPECT_LT(max_pos, 2.0);
  EXPECT_LT(max_psi, 1.0 * dp::kRadPerDeg);
  // The plant used every command it got: nothing rejected on the control bus.
  const auto& c = loop.plant_node->counters();
  EXPECT_EQ(c.e2e_rejected.value(), 0U);
  EXPECT_EQ(c.decode_errors.value(), 0U);
  EXPECT_EQ(c.unknown_id.value(), 0U);
  EXPECT_EQ(c.command_timeouts.value(), 0U);
  EXPECT_GT(c.commands_accepted.value(), 9000U);
  const auto& dc = loop.dp_node.decoder_counters();
  EXPECT_EQ(dc.unknown_source.value(), 0U);
  EXPECT_EQ(dc.not_available.value(), 0U);
  EXPECT_EQ(dc.e2e_rejected.value(), 0U);
}

TEST(AppPlantTest, PaperMoveConditionTwoReachesAndHoldsTarget) {
  ClosedLoop loop("paper_condition2_calm.toml", kGnssRateHz);
  ASSERT_NE(loop.plant, nullptr);
  const double north = 100.0, east = 100.0, psi = 30.0 * dp::kRadPerDeg;
  engage(loop, north, east, psi);
  double max_pos = 0.0, max_psi = 0.0;
  // 800 s; the reference model moves at <= 0.5 m/s. DP_APP_PLANT_MOVE_CYCLES overrides.
  const char* cycles_env = std::getenv("DP_APP_PLANT_MOVE_CYCLES");
  const int total = cycles_env != nullptr ? std::atoi(cycles_env) : 8000;
  for (int i = 60; i < total; ++i) {
    loop.cycle();
    if (i >= total - 1000) {  // the last 100 s
      max_pos = std::max(max_pos, loop.position_error(north, east));
      max_psi = std::max(max_psi, loop.heading_error(psi));
    }
  }
  std::cout << "paper move, condition 2: last 100 s position error max " << max_pos
            << " m, heading error max " << max_psi / dp::kRadPerDeg
            << " deg; position reference rejections "
            << loop.dp_node.alarm_raises(dp::app::Alarm::kPositionRefRejected).value() << "\n";
  EXPECT_LT(max_pos, 1.0);
  EXPECT_LT(max_psi, 1.0 * dp::kRadPerDeg);
  EXPECT_EQ(loop.non_finite, 0U);
  EXPECT_EQ(loop.dp_node.mode(), dp::app::DpMode::kDynamicPositioning);
}

// The sensor file's own GNSS rate (1 Hz). Before the observer took its thrust from the drives'
// feedback (firmware/app/README.md, cycle step 2) the loop drifted off (7.4 m, earlier hundreds of
// metres); stated bound 2 m.
TEST(AppPlantTest, StationKeepingWithTheSensorFilesGnssRate) {
  ClosedLoop loop("paper_condition2_calm.toml", 0.0);
  ASSERT_NE(loop.plant, nullptr);
  engage(loop, 0.0, 0.0, 0.0);
  double max_pos = 0.0;
  for (int i = 60; i < 10000; ++i) {
    loop.cycle();
    if (i >= 600) max_pos = std::max(max_pos, loop.position_error(0.0, 0.0));
  }
  std::cout << "station keeping, condition 2, GNSS 1 Hz: position error max " << max_pos
            << " m after the first 60 s\n";
  EXPECT_LT(max_pos, 2.0);
  EXPECT_EQ(loop.dp_node.mode(), dp::app::DpMode::kDynamicPositioning);
}

}  // namespace
