// Sensor faults of issue 5 against the truth generator: freeze, +10 m jump, 2 cm/s drift,
// dropout, all position references lost for 60 s. Each: detected (state, alarm flag, counter)
// and the LF position estimate error stays bounded (bounds stated per test).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "tests/unit/estimation/truth_sim.hpp"

namespace {

using dp::Status;
using dp::Vector3;
using dp::estimation::Estimator;
using dp::estimation::EstimatorInput;
using dp::estimation::EstimatorOutput;
using dp::estimation::ReferenceState;
using dp::estimation::test::paper_config;
using dp::estimation::test::pd_control;
using dp::estimation::test::TruthSim;

constexpr double kFaultStart_s = 600.0;  // after the bias has converged

struct FaultRun {
  double max_err_before{0.0};   ///< m, LF estimate vs truth before the fault
  double max_err_during{0.0};   ///< m, from the fault to the end
  double max_step_before{0.0};  ///< m, largest change of the estimate in one period before it
  double max_step_change{0.0};  ///< m, largest change of the estimate in one period after the fault
  double max_err_last_100s{0.0};
  double detect_s{-1.0};  ///< time from the fault to the alarm of the faulty reference
  std::size_t faulty{0};
};

using Mutator = std::function<void(double t_fault, EstimatorInput&)>;

FaultRun run_fault(std::size_t faulty, const Mutator& mutate, double end_s,
                   const std::function<void(double, const Estimator&, const EstimatorOutput&,
                                            double)>& observe = nullptr) {
  const auto cfg = paper_config();
  Estimator est;
  EXPECT_EQ(est.init(cfg), Status::kOk);
  TruthSim sim(cfg, 5);
  sim.b_env_ned = Vector3{6.0e4, -9.0e4, 1.5e6};
  Vector3 tau = Vector3::Zero();
  EstimatorOutput out;
  FaultRun r;
  r.faulty = faulty;
  Vector3 prev_eta = Vector3::Zero();
  while (sim.t_s < end_s) {
    EstimatorInput in = sim.measure(tau);
    const double t = sim.t_s;
    if (t >= kFaultStart_s) {
      mutate(t - kFaultStart_s, in);
    }
    EXPECT_EQ(est.step(in, out), Status::kOk);
    const double err = (out.eta.head<2>() - sim.eta.head<2>()).norm();
    if (t > 300.0 && t < kFaultStart_s) {
      r.max_err_before = std::max(r.max_err_before, err);
      r.max_step_before = std::max(r.max_step_before, (out.eta - prev_eta).head<2>().norm());
    }
    if (t > end_s - 100.0) {
      r.max_err_last_100s = std::max(r.max_err_last_100s, err);
    }
    if (t >= kFaultStart_s) {
      r.max_err_during = std::max(r.max_err_during, err);
      r.max_step_change = std::max(r.max_step_change, (out.eta - prev_eta).head<2>().norm());
      if (r.detect_s < 0.0 && faulty < 3 && out.position_alarm[faulty]) {
        r.detect_s = t - kFaultStart_s;
      }
    }
    if (observe) {
      observe(t, est, out, err);
    }
    prev_eta = out.eta;
    tau = pd_control(cfg.observer.mass, out.eta, out.nu, out.bias_ned);
    sim.advance(tau);
  }
  return r;
}

void report(const char* name, const FaultRun& r) {
  std::printf(
      "%s: detect %.1f s, err before %.3f m, during %.3f m, last 100 s %.3f m, "
      "max step before %.4f m after %.4f m\n",
      name, r.detect_s, r.max_err_before, r.max_err_during, r.max_err_last_100s, r.max_step_before,
      r.max_step_change);
}

// Frozen reference: identical fixes -> frozen after 10 samples (1 s); bound 1.0 m.
TEST(SensorFaults, FreezeDetectedWithinOneSecond) {
  EstimatorInput frozen_copy;
  bool have = false;
  const FaultRun r = run_fault(
      1,
      [&](double, EstimatorInput& in) {
        if (!have) {
          frozen_copy = in;
          have = true;
        }
        in.position[1].lat_rad = frozen_copy.position[1].lat_rad;
        in.position[1].lon_rad = frozen_copy.position[1].lon_rad;
      },
      700.0);
  report("freeze", r);
  EXPECT_GE(r.detect_s, 0.0);
  EXPECT_LE(r.detect_s, 1.05);
  EXPECT_LT(r.max_err_during, 1.0);
}

// +10 m jump north on one reference: rejected in the same period by the prediction test; the
// estimate does not jump (its largest change per period stays within 1.2x the fault-free one);
// bound 1.0 m.
TEST(SensorFaults, TenMetreJumpRejectedImmediately) {
  const auto cfg = paper_config();
  Estimator probe;
  ASSERT_EQ(probe.init(cfg), Status::kOk);
  const double dlat = 10.0 / 6.3818e6;  // 10 m of latitude at 60 deg N
  std::uint32_t jumps = 0;
  const FaultRun r = run_fault(
      2, [&](double, EstimatorInput& in) { in.position[2].lat_rad += dlat; }, 700.0,
      [&](double, const Estimator& e, const EstimatorOutput&, double) {
        jumps = e.positions().counters().jump_rejects.value();
      });
  report("jump", r);
  EXPECT_GE(r.detect_s, 0.0);
  EXPECT_LE(r.detect_s, 0.05);  // the first faulty period
  EXPECT_GT(jumps, 900U);       // every faulty fix for 100 s counted
  EXPECT_LT(r.max_step_change, 1.2 * r.max_step_before);
  EXPECT_LT(r.max_err_during, 1.0);
}

// 2 cm/s drift on one reference: median voting removes it once it is 1.5 m off (about 75 s);
// variance weighting limits its pull before that. Bound 1.0 m.
TEST(SensorFaults, SlowDriftVotedOut) {
  const double rate = 0.02 / 6.3818e6;  // rad of latitude per second for 2 cm/s
  const FaultRun r = run_fault(
      0, [&](double dt, EstimatorInput& in) { in.position[0].lat_rad += rate * dt; }, 900.0);
  report("drift", r);
  EXPECT_GT(r.detect_s, 40.0);
  EXPECT_LT(r.detect_s, 110.0);
  EXPECT_LT(r.max_err_during, 1.0);
}

// Dropout (no more samples): lost after the 2 s timeout; bound 1.0 m.
TEST(SensorFaults, DropoutTimesOut) {
  ReferenceState final_state = ReferenceState::kAccepted;
  const FaultRun r = run_fault(
      1, [&](double, EstimatorInput& in) { in.position[1].fresh = false; }, 700.0,
      [&](double, const Estimator& e, const EstimatorOutput&, double) {
        final_state = e.positions().state(1);
      });
  report("dropout", r);
  EXPECT_GE(r.detect_s, 1.9);
  EXPECT_LE(r.detect_s, 2.2);
  EXPECT_EQ(final_state, ReferenceState::kTimeout);
  EXPECT_LT(r.max_err_during, 1.0);
}

// All position references lost for 60 s: dead reckoning on the model, thrust and frozen bias
// (alarm), error during the 60 s below 3 m; the references are re-acquired afterwards, the alarm
// clears and the error returns below 1 m.
TEST(SensorFaults, AllReferencesLostSixtySecondsDeadReckons) {
  bool dr_seen = false;
  bool dr_at_end = true;
  double err_dr = 0.0;
  std::uint32_t entries = 0;
  const FaultRun r = run_fault(
      3,
      [&](double dt, EstimatorInput& in) {
        if (dt < 60.0) {
          for (auto& p : in.position) {
            p.fresh = false;
          }
        }
      },
      800.0,
      [&](double t, const Estimator& e, const EstimatorOutput& out, double err) {
        if (t > kFaultStart_s + 5.0 && t < kFaultStart_s + 60.0) {
          dr_seen = dr_seen || out.dead_reckoning;
        }
        if (t >= kFaultStart_s && t <= kFaultStart_s + 60.0) {
          err_dr = std::max(err_dr, err);
        }
        entries = e.counters().dead_reckoning_entries.value();
        dr_at_end = out.dead_reckoning;
      });
  report("all lost 60 s", r);
  EXPECT_TRUE(dr_seen);
  EXPECT_FALSE(dr_at_end);
  EXPECT_EQ(entries, 1U);
  EXPECT_LT(err_dr, 3.0);
  EXPECT_LT(r.max_err_last_100s, 1.0);
  RecordProperty("dead_reckoning_max_error_m", std::to_string(err_dr));
}

// 1 Hz position references at the 10 Hz control rate: the last fix is held in the nine periods
// between fixes (position_held), none is held in place of a missing fix, and the estimate stays
// as good as with 10 Hz references (LF position error below 1 m after 300 s).
TEST(SlowReferences, OneHertzFixesAreHeldBetweenFixes) {
  const auto cfg = paper_config();
  Estimator est;
  ASSERT_EQ(est.init(cfg), Status::kOk);
  TruthSim sim(cfg, 3);
  sim.b_env_ned = Vector3{6.0e4, -9.0e4, 1.5e6};
  Vector3 tau = Vector3::Zero();
  EstimatorOutput out;
  int step = 0;
  int held = 0;
  int fixes = 0;
  int held_after_gap = 0;
  double max_err = 0.0;
  while (sim.t_s < 700.0) {
    EstimatorInput in = sim.measure(tau);
    const bool gap = sim.t_s > 600.0 && sim.t_s < 603.05;  // fixes at 601, 602, 603 s missing
    for (auto& p : in.position) {
      p.fresh = p.fresh && (step % 10) == 0 && !gap;
    }
    ASSERT_EQ(est.step(in, out), Status::kOk);
    held += out.position_held ? 1 : 0;
    fixes += out.position_measured ? 1 : 0;
    if (sim.t_s > 601.05 && sim.t_s < 603.0 && out.position_held) {
      ++held_after_gap;
    }
    if (sim.t_s > 300.0) {
      max_err = std::max(max_err, (out.eta.head<2>() - sim.eta.head<2>()).norm());
    }
    tau = pd_control(cfg.observer.mass, out.eta, out.nu, out.bias_ned);
    sim.advance(tau);
    ++step;
  }
  std::printf("1 Hz fixes: %d fixes, %d held periods, LF error after 300 s %.3f m\n", fixes, held,
              max_err);
  EXPECT_NEAR(held, 9 * fixes, 30);
  EXPECT_EQ(held_after_gap, 0);
  EXPECT_LT(max_err, 1.0);
}

}  // namespace
