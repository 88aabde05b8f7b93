// The thruster command/feedback monitor (firmware/app/thruster_monitor.hpp) against a drive
// model of the test's own (first-order lag, rate limit, slew; time constant, delay and
// resolution of the feedback varied): silent fault-free, each silent failure found within a
// stated time, latched until reset, idle while not commanded, bad configuration refused.
#include "firmware/app/thruster_monitor.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numbers>

namespace dp::app {
namespace {

constexpr TimeNs kPeriod = 100 * kNsPerMs;
constexpr double kDt = 0.1;

allocation::AllocatorConfig layout() {
  allocation::AllocatorConfig c{};
  c.thruster_count = 2;
  allocation::ThrusterConfig& tunnel = c.thrusters[0];
  tunnel.type = allocation::ThrusterType::kTunnel;
  tunnel.min_thrust_N = -200e3;
  tunnel.max_thrust_N = 200e3;
  tunnel.rate_N_per_s = 40e3;
  tunnel.time_constant_s = 2.0;
  allocation::ThrusterConfig& az = c.thrusters[1];
  az.type = allocation::ThrusterType::kAzimuth;
  az.min_thrust_N = 0.0;
  az.max_thrust_N = 300e3;
  az.rate_N_per_s = 60e3;
  az.slew_rad_per_s = 0.2;
  az.time_constant_s = 2.5;
  return c;
}

enum class Fault { kNone, kStuckAt, kStuckHere, kDriveOff, kAzimuthStuck, kFeedbackFrozen };

// A drive with its own time constant (time_constant_scale x the file's), its feedback
// quantised to the DBC's 1e-4 and `delay_cycles` old.
struct Drive {
  allocation::ThrusterConfig cfg;
  double time_constant_scale{1.0};
  std::size_t delay_cycles{1};
  Fault fault{Fault::kNone};
  double stuck_ratio{0.0};
  double ratio{0.0};
  double azimuth{0.0};
  std::deque<ThrusterFeedback> sent{};
  ThrusterFeedback frozen{};

  ThrusterFeedback step(const ThrusterCommand& c) {
    double target =
        c.enable ? std::clamp(c.demand_ratio, cfg.min_thrust_N / cfg.max_thrust_N, 1.0) : 0.0;
    if (fault == Fault::kStuckAt) target = stuck_ratio;
    if (fault == Fault::kStuckHere) target = ratio;
    if (fault == Fault::kDriveOff) target = cfg.min_thrust_N < 0.0 ? -1.0 : 1.0;
    const double tc = cfg.time_constant_s * time_constant_scale;
    double d = (target - ratio) * (1.0 - std::exp(-kDt / tc));
    const double max_d = cfg.rate_N_per_s / cfg.max_thrust_N * kDt;
    ratio += std::clamp(d, -max_d, max_d);
    if (cfg.type == allocation::ThrusterType::kAzimuth && fault != Fault::kAzimuthStuck &&
        fault != Fault::kStuckHere && fault != Fault::kStuckAt) {
      const double err = dp::wrap_to_pi(c.azimuth_rad - azimuth);
      azimuth = dp::wrap_to_pi(
          azimuth + std::clamp(err, -cfg.slew_rad_per_s * kDt, cfg.slew_rad_per_s * kDt));
    }
    ThrusterFeedback fb{};
    fb.ready = true;
    fb.thrust_ratio = std::round(ratio * 1e4) * 1e-4;
    fb.azimuth_rad = std::round(azimuth * 1e4) * 1e-4;
    if (fault == Fault::kFeedbackFrozen) {
      fb = frozen;
    } else {
      frozen = fb;
    }
    sent.push_back(fb);
    if (sent.size() <= delay_cycles) return sent.front();
    const ThrusterFeedback out = sent.front();
    sent.pop_front();
    return out;
  }
};

// Station-keeping-like commands: a slow wander with a gust every 40 s; with `saturate`, 30 s at
// the full limit every 100 s as well (a drive that reaches its target and holds it while the
// slower expected response still creeps towards it must not read as frozen).
ThrusterCommand command_at(double t, const allocation::ThrusterConfig& cfg, bool saturate) {
  ThrusterCommand c{};
  c.enable = true;
  double base = 0.25 * std::sin(2.0 * std::numbers::pi * t / 60.0) +
                0.2 * std::sin(2.0 * std::numbers::pi * t / 17.0) +
                (std::fmod(t, 40.0) < 8.0 ? 0.3 : 0.0);
  if (saturate && std::fmod(t, 100.0) >= 50.0 && std::fmod(t, 100.0) < 80.0) base = 2.0;
  c.demand_ratio = std::min(1.0, cfg.min_thrust_N < 0.0 ? base : 0.4 + 0.5 * base);
  c.azimuth_rad = dp::wrap_to_two_pi(1.0 * std::sin(2.0 * std::numbers::pi * t / 90.0));
  return c;
}

struct Outcome {
  bool detected{false};
  double detected_s{0.0};
  ThrusterMismatch cause{ThrusterMismatch::kNone};
};

// Runs unit k for duration_s; the fault starts at fault_s. Commands are rate limited as the
// allocator's are (the same rate as the drive's).
Outcome run(std::size_t k, Drive drive, Fault fault, double fault_s, double duration_s,
            bool saturate = false) {
  const allocation::AllocatorConfig cfg = layout();
  ThrusterMonitor m;
  EXPECT_EQ(m.init(ThrusterMonitorConfig{}, cfg), Status::kOk);
  drive.cfg = cfg.thrusters[k];
  ThrusterCommand sent{};
  ThrusterFeedback fb{};
  fb.ready = true;
  double last_ratio = 0.0;
  Outcome r{};
  const auto cycles = static_cast<int>(duration_s / kDt);
  for (int i = 0; i < cycles; ++i) {
    const double t = i * kDt;
    if (t >= fault_s && drive.fault == Fault::kNone && fault != Fault::kNone) {
      drive.fault = fault;
    }
    m.update(k, sent, true, fb, static_cast<TimeNs>(i) * kPeriod);
    if (m.mismatch(k) && !r.detected) {
      r.detected = true;
      r.detected_s = t - fault_s;
      r.cause = m.cause(k);
    }
    ThrusterCommand c = command_at(t, drive.cfg, saturate);
    const double max_step = drive.cfg.rate_N_per_s / drive.cfg.max_thrust_N * kDt;
    c.demand_ratio = std::clamp(c.demand_ratio, last_ratio - max_step, last_ratio + max_step);
    last_ratio = c.demand_ratio;
    if (m.mismatch(k)) c = ThrusterCommand{};  // DpNode stops the unit
    fb = drive.step(c);
    sent = c;
  }
  return r;
}

TEST(ThrusterMonitor, SilentWhenTheDriveFollowsEvenWithTwiceItsTimeConstant) {
  for (std::size_t k : {0U, 1U}) {
    for (double scale : {0.5, 1.0, 2.0}) {
      for (std::size_t delay : {0U, 1U, 2U}) {
        for (bool saturate : {false, true}) {
          Drive d{};
          d.time_constant_scale = scale;
          d.delay_cycles = delay;
          const Outcome r = run(k, d, Fault::kNone, 0.0, 600.0, saturate);
          EXPECT_FALSE(r.detected)
              << "unit " << k << " tc x" << scale << " delay " << delay
              << (saturate ? " saturating" : "") << ": cause " << static_cast<int>(r.cause);
        }
      }
    }
  }
}

TEST(ThrusterMonitor, FindsEachSilentFailure) {
  struct Case {
    std::size_t unit;
    Fault fault;
    double stuck_ratio;
    ThrusterMismatch cause;
    double bound_s;
  };
  const Case cases[] = {
      {0U, Fault::kStuckAt, 0.9, ThrusterMismatch::kThrust, 6.0},
      {0U, Fault::kDriveOff, 0.0, ThrusterMismatch::kThrust, 5.0},
      {1U, Fault::kDriveOff, 0.0, ThrusterMismatch::kThrust, 8.0},
      {1U, Fault::kAzimuthStuck, 0.0, ThrusterMismatch::kAzimuth, 30.0},
      {0U, Fault::kFeedbackFrozen, 0.0, ThrusterMismatch::kFrozen, 10.0},
      {0U, Fault::kStuckHere, 0.0, ThrusterMismatch::kFrozen, 10.0},
  };
  for (const Case& c : cases) {
    Drive d{};
    d.stuck_ratio = c.stuck_ratio;
    const Outcome r = run(c.unit, d, c.fault, 100.0, 200.0);
    ASSERT_TRUE(r.detected) << "fault " << static_cast<int>(c.fault);
    EXPECT_EQ(r.cause, c.cause) << "fault " << static_cast<int>(c.fault);
    EXPECT_GE(r.detected_s, 0.0) << "fault " << static_cast<int>(c.fault);
    EXPECT_LE(r.detected_s, c.bound_s) << "fault " << static_cast<int>(c.fault);
  }
}

TEST(ThrusterMonitor, LatchedUntilResetAndIdleWhileNotCommanded) {
  const allocation::AllocatorConfig cfg = layout();
  ThrusterMonitor m;
  ASSERT_EQ(m.init(ThrusterMonitorConfig{}, cfg), Status::kOk);
  ThrusterCommand on{};
  on.enable = true;
  on.demand_ratio = 0.8;
  ThrusterFeedback fb{};
  fb.ready = true;
  // Disabled: a feedback far from any command is not compared.
  ThrusterCommand off{};
  off.demand_ratio = 0.8;
  fb.thrust_ratio = -0.9;
  for (int i = 0; i < 100; ++i) m.update(0, off, true, fb, i * kPeriod);
  EXPECT_FALSE(m.mismatch(0));
  // Unusable feedback (not ready / faulted / stale): not compared either.
  for (int i = 100; i < 200; ++i) m.update(0, on, false, fb, i * kPeriod);
  EXPECT_FALSE(m.mismatch(0));
  // Commanded +0.8 while the drive reports -0.9 and moves away from it.
  for (int i = 200; i < 300 && !m.mismatch(0); ++i) {
    fb.thrust_ratio = -0.9 - 1e-3 * (i - 200);
    m.update(0, on, true, fb, i * kPeriod);
  }
  ASSERT_TRUE(m.mismatch(0));
  EXPECT_EQ(m.counters().detections.value(), 1U);
  // Latched: a good feedback does not clear it.
  fb.thrust_ratio = 0.0;
  for (int i = 300; i < 400; ++i) m.update(0, on, true, fb, i * kPeriod);
  EXPECT_TRUE(m.mismatch(0));
  EXPECT_FALSE(m.mismatch(1));
  EXPECT_TRUE(m.reset());
  EXPECT_FALSE(m.reset());  // nothing left to clear: not counted
  EXPECT_FALSE(m.mismatch(0));
  EXPECT_EQ(m.counters().resets.value(), 1U);
  EXPECT_EQ(m.counters().detections.value(), 1U);  // counters never decrease
  EXPECT_FALSE(m.mismatch(99));                    // out of range: no unit, no latch
}

TEST(ThrusterMonitor, RefusesBadConfiguration) {
  const allocation::AllocatorConfig good = layout();
  ThrusterMonitor m;
  ThrusterMonitorConfig c{};
  c.thrust_tolerance_ratio = 0.0;
  EXPECT_EQ(m.init(c, good), Status::kInvalidArgument);
  c = ThrusterMonitorConfig{};
  c.azimuth_tolerance_rad = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(m.init(c, good), Status::kInvalidArgument);
  c = ThrusterMonitorConfig{};
  c.freeze_ns = 0;
  EXPECT_EQ(m.init(c, good), Status::kInvalidArgument);
  allocation::AllocatorConfig bad = good;
  bad.thrusters[1].slew_rad_per_s = 0.0;  // an azimuth that cannot turn
  EXPECT_EQ(m.init(ThrusterMonitorConfig{}, bad), Status::kInvalidArgument);
  bad = good;
  bad.thrusters[0].time_constant_s = -1.0;
  EXPECT_EQ(m.init(ThrusterMonitorConfig{}, bad), Status::kInvalidArgument);
  EXPECT_EQ(m.init(ThrusterMonitorConfig{}, good), Status::kOk);
}

}  // namespace
}  // namespace dp::app
