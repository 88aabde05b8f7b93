// Observer behaviour against the test's own truth generator (truth_sim.hpp): closed loop with a PD
// station-keeping law, constant environmental force, synthetic waves and noise.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/unit/estimation/truth_sim.hpp"

namespace {

using dp::Status;
using dp::Vector3;
using dp::estimation::Estimator;
using dp::estimation::EstimatorOutput;
using dp::estimation::test::paper_config;
using dp::estimation::test::pd_control;
using dp::estimation::test::TruthSim;

struct RunStats {
  double max_vel_err_late{0.0};  ///< m/s, over the last 300 s
  double rms_vel_err_late{0.0};
  double max_pos_err_late{0.0};              ///< m, LF estimate vs truth LF position
  Vector3 bias_body_final{Vector3::Zero()};  ///< NED bias, mean over the last 300 s
  double wf_thrust_std{0.0};  ///< N, wave-frequency part of the surge+sway thrust demand
};

// High-pass (1 - first-order low-pass, 20 s) keeps the wave-frequency part of a signal.
class HighPass {
 public:
  double operator()(double x) {
    lp_ += (x - lp_) * 0.1 / 20.0;
    return x - lp_;
  }

 private:
  double lp_{0.0};
};

RunStats run(bool use_filter, double duration_s) {
  const auto cfg = paper_config();
  Estimator est;
  EXPECT_EQ(est.init(cfg), Status::kOk);
  TruthSim sim(cfg, 3);
  // Mean environmental force (NED): ~condition-1 magnitude (wind 10 m/s, current 0.5 m/s,
  // mean drift) for this hull: 60 kN north, -90 kN east, 1.5 MN m.
  sim.b_env_ned = Vector3{6.0e4, -9.0e4, 1.5e6};
  Vector3 tau = Vector3::Zero();
  EstimatorOutput out;
  RunStats st;
  HighPass hx;
  HighPass hy;
  double wf_sq = 0.0;
  double vel_sq = 0.0;
  int n_late = 0;
  int n_wf = 0;
  Vector3 raw_vel = Vector3::Zero();
  const int steps = static_cast<int>(duration_s / dp::estimation::test::kDt);
  for (int k = 0; k < steps; ++k) {
    EXPECT_EQ(est.step(sim.measure(tau), out), Status::kOk);
    if (use_filter) {
      tau = pd_control(cfg.observer.mass, out.eta, out.nu, out.bias_ned);
    } else {
      // Raw: noisy position straight from the sensor and a noise-free measured velocity that
      // includes the wave-frequency motion (body), bias from the observer, so only the wave
      // filtering differs (generous to the raw case: no differentiation noise).
      const Vector3 raw = sim.raw_measurement();
      raw_vel = sim.nu + dp::rotation_ned_from_body(raw.z()).transpose() * sim.waves.rate(sim.t_s);
      (void)k;
      tau = pd_control(cfg.observer.mass, raw, raw_vel, out.bias_ned);
    }
    const double t = sim.t_s;
    if (t > 200.0) {
      const double fx = hx(tau.x());
      const double fy = hy(tau.y());
      wf_sq += fx * fx + fy * fy;
      ++n_wf;
    } else {
      (void)hx(tau.x());
      (void)hy(tau.y());
    }
    if (t > duration_s - 300.0) {
      const double ev = (out.nu.head<2>() - sim.nu.head<2>()).norm();
      st.max_vel_err_late = std::max(st.max_vel_err_late, ev);
      vel_sq += ev * ev;
      ++n_late;
      st.bias_body_final += out.bias_ned;  // time mean over the window (below)
      st.max_pos_err_late =
          std::max(st.max_pos_err_late, (out.eta.head<2>() - sim.eta.head<2>()).norm());
    }
    sim.advance(tau);
  }
  st.rms_vel_err_late = std::sqrt(vel_sq / n_late);
  st.bias_body_final /= n_late;
  st.wf_thrust_std = std::sqrt(wf_sq / n_wf);
  return st;
}

// Velocity estimate converges, LF position estimate converges, bias converges to the applied
// mean environmental force within 5 % (Fossen and Strand 1999 observer, MSS gains).
TEST(Observer, ConvergesToTruthWithWavesAndNoise) {
  const RunStats st = run(true, 3000.0);
  EXPECT_LT(st.rms_vel_err_late, 0.02);
  EXPECT_LT(st.max_vel_err_late, 0.06);
  EXPECT_LT(st.max_pos_err_late, 0.8);
  const Vector3 b_true{6.0e4, -9.0e4, 1.5e6};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(st.bias_body_final(i), b_true(i), 0.05 * std::fabs(b_true(i))) << i;
  }
  RecordProperty("rms_velocity_error_m_s", std::to_string(st.rms_vel_err_late));
  RecordProperty("bias_north_ratio", std::to_string(st.bias_body_final.x() / b_true.x()));
  RecordProperty("bias_east_ratio", std::to_string(st.bias_body_final.y() / b_true.y()));
  RecordProperty("bias_yaw_ratio", std::to_string(st.bias_body_final.z() / b_true.z()));
  std::printf("vel rms %.4f max %.4f pos max %.3f bias ratios %.4f %.4f %.4f\n",
              st.rms_vel_err_late, st.max_vel_err_late, st.max_pos_err_late,
              st.bias_body_final.x() / b_true.x(), st.bias_body_final.y() / b_true.y(),
              st.bias_body_final.z() / b_true.z());
}

// The wave filter removes the wave-frequency motion from the feedback: the wave-frequency part of
// the thrust demand is at least 10x smaller than with the raw measurements.
TEST(Observer, WaveFilterCutsWaveFrequencyThrustTenfold) {
  const RunStats filtered = run(true, 600.0);
  const RunStats raw = run(false, 600.0);
  const double ratio = raw.wf_thrust_std / filtered.wf_thrust_std;
  std::printf("WF thrust std raw %.0f N filtered %.0f N ratio %.1f\n", raw.wf_thrust_std,
              filtered.wf_thrust_std, ratio);
  RecordProperty("wf_thrust_ratio", std::to_string(ratio));
  EXPECT_GT(ratio, 10.0);
}

TEST(Observer, InitRejectsBadGains) {
  auto cfg = paper_config();
  dp::estimation::PassiveObserver obs;
  EXPECT_EQ(obs.init(cfg.observer), Status::kOk);
  auto bad = cfg.observer;
  bad.cutoff_rad_s = Vector3::Constant(0.5);  // below w0: no notch
  EXPECT_EQ(obs.init(bad), Status::kInvalidArgument);
  bad = cfg.observer;
  bad.mass(0, 0) = -1.0;
  EXPECT_EQ(obs.init(bad), Status::kInvalidArgument);
  Estimator est;
  dp::estimation::EstimatorOutput out;
  EXPECT_EQ(est.step(dp::estimation::EstimatorInput{}, out), Status::kNotInitialised);
}

}  // namespace
