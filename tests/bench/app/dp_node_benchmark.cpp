// One full DpNode cycle without I/O: drain + decode of a realistic set of frames (3 GNSS,
// 3 gyros with rate of turn, wind, attitude every 10th cycle, 7 thruster feedbacks, the operator
// heartbeat every 10th cycle), estimate, modes/setpoint, NMPC, allocation, encode + send of 12
// frames, on MemoryBus nodes, in DP. Only run_cycle() is timed (manual time); feeding the frames
// and moving them between nodes is not. Goal (issue 6): <= 20 us median. The reported time is
// the thread CPU time of run_cycle() (manual time), wall_us its wall-clock mean.
#include <benchmark/benchmark.h>

#include <time.h>

#include <chrono>
#include <memory>

#include "firmware/app/dp_node.hpp"
#include "firmware/operator/operator_panel.hpp"
#include "firmware/vessel/default_vessel.hpp"
#include "hal/can/memory_bus.hpp"
#include "tests/unit/app/frame_player.hpp"
#include "tests/unit/app/test_keys.hpp"

namespace {

using Segment = dp::hal::MemoryBusSegment<3, 256>;

struct Bench {
  Segment sensor_seg;
  Segment control_seg;
  Segment::Node fw_sensor;
  Segment::Node fw_control;
  Segment::Node player_sensor;
  Segment::Node player_control;
  dp::test::FramePlayer player;
  dp::app::DpNode node;
  dp::app::DpNodeConfig cfg;
  dp::TimeNs now{0};

  bool setup(dp::app::ControllerKind kind) {
    if (sensor_seg.attach(fw_sensor) != dp::Status::kOk ||
        sensor_seg.attach(player_sensor) != dp::Status::kOk ||
        control_seg.attach(fw_control) != dp::Status::kOk ||
        control_seg.attach(player_control) != dp::Status::kOk ||
        dp::vessel::default_vessel_node_config(cfg) != dp::Status::kOk) {
      return false;
    }
    cfg.controller_kind = kind;
    dp::test::use_test_keys(cfg);
    player.set_layout(cfg.allocator);
    if (node.init(cfg, fw_sensor, fw_control) != dp::Status::kOk) {
      return false;
    }
    if (signer.init(dp::test::test_operator_key()) != dp::Status::kOk) {
      return false;
    }
    for (int i = 0; i < 40; ++i) {
      // engage with a setpoint 20 m north (one command per cycle, as a panel sends)
      feed(i >= 30 ? dp::app::ModeRequest::kDynamicPositioning : dp::app::ModeRequest::kNoChange);
      (void)node.run_cycle(now);
      drain();
    }
    return node.mode() != dp::app::DpMode::kStandby;
  }
  // One OperatorCommand and its authenticator, as the panel sends each cycle (issue 16: the
  // node verifies it in the measured cycle).
  void send_operator(dp::app::ModeRequest mode) {
    dp::hal::CanFrame f{};
    (void)dp::op::encode_operator_command(op, mode, 20.0, 0.0, 0.5, f);
    dp::hal::CanFrame auth{};
    (void)signer.sign(f, now, auth);  // the node's freshness clock is the cycle time
    (void)player_control.send(f, now + dp::kNsPerS);
    (void)player_control.send(auth, now + dp::kNsPerS);
  }
  dp::protocol::E2eSender op{static_cast<std::uint16_t>(dp::protocol::kIdOperatorCommand)};
  dp::security::AuthSigner signer;
  void feed(dp::app::ModeRequest mode = dp::app::ModeRequest::kNoChange) {
    send_operator(mode);
    (void)player.play_sensors(player_sensor, now);
    (void)player.play_control(player_control, now, cfg.allocator.thruster_count);
    sensor_seg.deliver(now);
    control_seg.deliver(now);
  }
  void drain() {
    control_seg.deliver(now);
    dp::hal::CanRxFrame rx{};
    while (player_control.receive(rx) == dp::Status::kOk) {
      player.on_control_frame(rx);
    }
    now += cfg.period_ns;
  }
};

// CPU time of this thread: the machine is shared (2 cores, several builds), so wall time of a
// 20 us section mostly measures preemption; the wall-clock mean is reported as wall_us.
double thread_cpu_s() {
  timespec ts{};
  (void)clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

void run(benchmark::State& state, dp::app::ControllerKind kind) {
  auto owner = std::make_unique<Bench>();  // large: on the heap, outside the timed region
  Bench& b = *owner;
  if (!b.setup(kind)) {
    state.SkipWithError("DpNode did not engage");
    return;
  }
  double wall_s = 0.0;
  std::int64_t n = 0;
  for (auto _ : state) {
    b.feed();
    const double c0 = thread_cpu_s();
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(b.node.run_cycle(b.now));
    const auto t1 = std::chrono::steady_clock::now();
    const double c1 = thread_cpu_s();
    state.SetIterationTime(c1 - c0);
    wall_s += std::chrono::duration<double>(t1 - t0).count();
    ++n;
    b.drain();
  }
  state.counters["wall_us"] = n > 0 ? 1e6 * wall_s / static_cast<double>(n) : 0.0;
  state.counters["frames_in"] = 19.2;  // 17.2 + the operator command and its authenticator
  state.counters["auth_verified"] =
      static_cast<double>(b.node.operator_auth().counters(0).authentic.value());
  state.counters["frames_out"] = static_cast<double>(b.node.telemetry().frames_sent);
}

void BM_DpNodeCycleNmpcPaper(benchmark::State& state) {
  run(state, dp::app::builtin_controller("nmpc_paper"));
}
void BM_DpNodeCycleNmpcConstrained(benchmark::State& state) {
  run(state, dp::app::builtin_controller("nmpc_constrained"));
}
void BM_DpNodeCyclePid(benchmark::State& state) {
  run(state, dp::app::builtin_controller("pid"));
}

BENCHMARK(BM_DpNodeCycleNmpcPaper)->UseManualTime()->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_DpNodeCycleNmpcConstrained)
    ->UseManualTime()
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_DpNodeCyclePid)->UseManualTime()->Repetitions(5)->ReportAggregatesOnly(true);

// The MAC's share of the cycle (issue 16): signing one thruster command (dpfw does 7 per cycle)
// and verifying one pair (the operator command).
void BM_AuthSign(benchmark::State& state) {
  dp::security::AuthSigner s;
  if (s.init(dp::test::test_dpfw_key()) != dp::Status::kOk) {
    state.SkipWithError("key");
    return;
  }
  dp::hal::CanFrame d{};
  d.id = dp::protocol::kIdThrusterCommandBase;
  d.dlc = 8U;
  dp::hal::CanFrame a{};
  dp::TimeNs t = 1'800'000'000'000 * dp::kNsPerMs;
  for (auto _ : state) {
    t += dp::kNsPerMs;
    benchmark::DoNotOptimize(s.sign(d, t, a));
    benchmark::DoNotOptimize(a);
  }
}
void BM_AuthSignAndVerifyPair(benchmark::State& state) {
  dp::security::AuthSigner s;
  dp::security::AuthVerifier v;
  const std::array<std::uint32_t, 2> ids{dp::protocol::kIdOperatorCommand,
                                         dp::protocol::kIdAlertAcknowledge};
  if (s.init(dp::test::test_operator_key()) != dp::Status::kOk ||
      v.init(dp::test::test_operator_key(), ids, {}) != dp::Status::kOk) {
    state.SkipWithError("key");
    return;
  }
  dp::hal::CanFrame d{};
  d.id = dp::protocol::kIdOperatorCommand;
  d.dlc = 8U;
  dp::hal::CanFrame a{};
  dp::hal::CanRxFrame out{};
  dp::TimeNs t = 1'800'000'000'000 * dp::kNsPerMs;
  for (auto _ : state) {  // sign (BM_AuthSign) + verify
    t += dp::kNsPerMs;
    (void)s.sign(d, t, a);
    benchmark::DoNotOptimize(v.on_frame(dp::hal::CanRxFrame{d, t}, t, out));
    benchmark::DoNotOptimize(v.on_frame(dp::hal::CanRxFrame{a, t}, t, out));
  }
}
BENCHMARK(BM_AuthSign);
BENCHMARK(BM_AuthSignAndVerifyPair);

}  // namespace
