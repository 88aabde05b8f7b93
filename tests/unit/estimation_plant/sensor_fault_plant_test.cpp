// Sensor faults of issue 5 injected between the plant's GNSS samples (1 Hz, three receivers) and
// the estimator input, in condition 1 with waves, at t = 600 s (loop settled), controller on the
// estimate: freeze, +10 m jump, 2 cm/s drift, dropout, all position references lost for 60 s.
// Each is detected (reference state, alarm flag, counter) and handled, and the low-frequency
// position error |eta_hat - LF(eta_true)| (truth low-passed at 0.2 rad/s, zero phase) stays
// within the bound stated per test (measured values in the comments and the README).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "tests/unit/estimation_plant/plant_loop.hpp"

namespace dp::estimation::plant_test {
namespace {

constexpr double kFault_s = 600.0;
constexpr double kAlertDelay_s = 3.0;  // firmware/config/dpfw_defaults.json alarm_delay_reference_rejected_s
constexpr double kMetrePerRadLat = 6.3818e6;  // meridian radius of curvature at 60 deg N, m/rad
// Bounds on the LF position error (measured in the comments of each test). Before any fault the
// error is up to 1.0 m: wave-frequency motion left in eta_hat plus the receivers' 0.2-0.4 m biases.
constexpr double kBoundSingleM = 1.5;         // one faulty receiver out of three
constexpr double kBoundDriftM = 2.5;          // drift: pulls the fused fix before it is voted out
constexpr double kBoundDeadReckoningM = 6.0;  // 60 s without any position reference

struct FaultResult {
  double err_before{0.0};      ///< max LF position error over 300-600 s, m
  double err_during{0.0};      ///< max LF position error from the fault to the end, m
  double err_last{0.0};        ///< max over the last 60 s, m
  double detect_s{-1.0};       ///< fault to the faulty reference's alarm
  int false_alarm_periods{0};  ///< other references alarmed after the fault (periods)
  bool dead_reckoning_seen{false};
};

FaultResult run(std::size_t faulty, const FaultHook& hook, double end_s,
                PlantLoop** keep = nullptr) {
  LoopOptions o;
  o.fault = [hook](double t, EstimatorInput& in) {
    if (t >= kFault_s) {
      hook(t - kFault_s, in);
    }
  };
  auto* loop = new PlantLoop(o);
  loop->run_until(end_s);
  const auto& s = loop->samples();
  std::vector<double> n, e;
  for (const Sample& x : s) {
    n.push_back(x.eta_true.x());
    e.push_back(x.eta_true.y());
  }
  const auto nl = zero_phase_lowpass(n, kPeriodS, 0.2);
  const auto el = zero_phase_lowpass(e, kPeriodS, 0.2);
  FaultResult r;
  double spell_start = -1.0;  // the faulty reference's present unbroken alarm spell
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double t = s[i].t_s;
    const double err = std::hypot(s[i].eta_hat.x() - nl[i], s[i].eta_hat.y() - el[i]);
    if (t >= 300.0 && t < kFault_s) {
      r.err_before = std::max(r.err_before, err);
    }
    if (t >= kFault_s) {
      r.err_during = std::max(r.err_during, err);
      // Detected: the faulty reference's alarm held for kAlertDelay_s without a break (DpNode's
      // alert delay, alarm_delay_reference_rejected_s); detection time = the spell's start. A
      // single fix outside a gate at noise level is counted by the estimator, not a detection.
      if (faulty < kMaxReferences && s[i].position_alarm[faulty]) {
        if (spell_start < 0.0) spell_start = t;
        if (r.detect_s < 0.0 && t - spell_start >= kAlertDelay_s - 1e-9) {
          r.detect_s = spell_start - kFault_s;
        }
      } else {
        spell_start = -1.0;
      }
      for (std::size_t k = 0; k < kMaxReferences; ++k) {
        if (k != faulty && faulty < kMaxReferences && s[i].position_alarm[k]) {
          ++r.false_alarm_periods;
        }
      }
      r.dead_reckoning_seen = r.dead_reckoning_seen || s[i].dead_reckoning;
    }
    if (t >= end_s - 60.0) {
      r.err_last = std::max(r.err_last, err);
    }
  }
  if (keep != nullptr) {
    *keep = loop;
  } else {
    delete loop;
  }
  return r;
}

void report(const char* name, const FaultResult& r) {
  std::printf(
      "%s: detected after %.1f s, LF error before %.2f m, after the fault %.2f m, last 60 s "
      "%.2f m, other references alarmed %d periods\n",
      name, r.detect_s, r.err_before, r.err_during, r.err_last, r.false_alarm_periods);
}

// Freeze of receiver 1 (the same lat/lon repeated at 1 Hz): frozen after 10 identical samples
// (10 s at 1 Hz), or voted out earlier once the wave motion takes it 1.5 m from the median.
TEST(PlantSensorFaults, FreezeDetectedAndRemoved) {
  bool have = false;
  double lat = 0.0, lon = 0.0;
  PlantLoop* loop = nullptr;
  const FaultResult r = run(
      1,
      [&](double, EstimatorInput& in) {
        if (in.position[1].fresh) {
          if (!have) {
            lat = in.position[1].lat_rad;
            lon = in.position[1].lon_rad;
            have = true;
          }
          in.position[1].lat_rad = lat;
          in.position[1].lon_rad = lon;
        }
      },
      700.0, &loop);
  report("freeze", r);
  EXPECT_GE(r.detect_s, 0.0);
  EXPECT_LE(r.detect_s, 10.5);
  EXPECT_GE(loop->estimator().positions().counters().frozen.value() +
                loop->estimator().positions().counters().vote_rejects.value(),
            1U);
  EXPECT_LT(r.err_before, kBoundSingleM);  // measured 0.91 m (1.01 m before issue 12)
  EXPECT_LT(r.err_during, kBoundSingleM);  // measured 0.78 m, detected after 9.0 s
  delete loop;
}

// +10 m north on receiver 2: rejected by the prediction (jump) test at its first fix, every
// faulty fix counted; the estimate does not follow it.
TEST(PlantSensorFaults, TenMetreJumpRejected) {
  PlantLoop* loop = nullptr;
  const FaultResult r = run(
      2, [](double, EstimatorInput& in) { in.position[2].lat_rad += 10.0 / kMetrePerRadLat; },
      700.0, &loop);
  report("jump", r);
  EXPECT_GE(r.detect_s, 0.0);
  EXPECT_LE(r.detect_s, 1.05);
  EXPECT_GE(loop->estimator().positions().counters().jump_rejects.value(), 90U);
  EXPECT_LT(r.err_during, kBoundSingleM);  // measured 0.74 m, rejected at the first fix
  delete loop;
}

// 2 cm/s northward drift of receiver 0: voted out by the median of three once it is more than
// 1.5 m off (about 75 s plus noise); variance weighting reduces its pull before.
TEST(PlantSensorFaults, DriftVotedOut) {
  PlantLoop* loop = nullptr;
  const FaultResult r = run(
      0,
      [](double dt, EstimatorInput& in) { in.position[0].lat_rad += 0.02 * dt / kMetrePerRadLat; },
      900.0, &loop);
  report("drift", r);
  EXPECT_GT(r.detect_s, 20.0);
  EXPECT_LT(r.detect_s, 150.0);
  EXPECT_GE(loop->estimator().positions().counters().vote_rejects.value(), 1U);
  EXPECT_LT(r.err_during, kBoundDriftM);  // measured 1.15 m, held out from 60 s on
  EXPECT_LT(r.err_last, kBoundSingleM);   // measured 0.85 m
  delete loop;
}

// Receiver 1 stops sending from t = 600 s: timed out when silent for more than 2 s, i.e. 2.1 s
// after its last fix at 599 s (1 Hz), 1.1 s after the first missing one.
TEST(PlantSensorFaults, DropoutTimesOut) {
  PlantLoop* loop = nullptr;
  const FaultResult r = run(
      1, [](double, EstimatorInput& in) { in.position[1].fresh = false; }, 700.0, &loop);
  report("dropout", r);
  EXPECT_GE(r.detect_s, 1.0);
  EXPECT_LE(r.detect_s, 2.2);
  EXPECT_EQ(loop->estimator().positions().state(1), ReferenceState::kTimeout);
  EXPECT_GE(loop->estimator().positions().counters().timeouts.value(), 1U);
  EXPECT_LT(r.err_during, kBoundSingleM);  // measured 0.75 m
  delete loop;
}

// All three receivers silent for 60 s: dead reckoning on the model, the known thrust and the
// frozen bias (alarm + counter), then re-acquisition; error during the loss and after it bounded.
TEST(PlantSensorFaults, AllReferencesLostSixtySeconds) {
  PlantLoop* loop = nullptr;
  const FaultResult r = run(
      kMaxReferences,
      [](double dt, EstimatorInput& in) {
        if (dt < 60.0) {
          for (auto& p : in.position) {
            p.fresh = false;
          }
        }
      },
      800.0, &loop);
  report("all lost 60 s", r);
  double err_loss = 0.0;
  bool dr_at_end = true;
  {
    const auto& s = loop->samples();
    std::vector<double> n, e;
    for (const Sample& x : s) {
      n.push_back(x.eta_true.x());
      e.push_back(x.eta_true.y());
    }
    const auto nl = zero_phase_lowpass(n, kPeriodS, 0.2);
    const auto el = zero_phase_lowpass(e, kPeriodS, 0.2);
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (s[i].t_s >= kFault_s && s[i].t_s <= kFault_s + 60.0) {
        err_loss =
            std::max(err_loss, std::hypot(s[i].eta_hat.x() - nl[i], s[i].eta_hat.y() - el[i]));
      }
    }
    dr_at_end = s.back().dead_reckoning;
  }
  std::printf("all lost 60 s: dead-reckoning error %.2f m\n", err_loss);
  RecordProperty("dead_reckoning_error_m", std::to_string(err_loss));
  EXPECT_TRUE(r.dead_reckoning_seen);
  EXPECT_FALSE(dr_at_end);
  EXPECT_EQ(loop->estimator().counters().dead_reckoning_entries.value(), 1U);
  EXPECT_LT(err_loss, kBoundDeadReckoningM);  // measured 4.0 m
  EXPECT_LT(r.err_last, kBoundSingleM);       // re-acquired: measured 0.56 m
  delete loop;
}

}  // namespace
}  // namespace dp::estimation::plant_test
