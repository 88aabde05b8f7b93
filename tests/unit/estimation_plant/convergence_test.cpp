// Plant-in-the-loop convergence in the paper's environment condition 1 (Wang et al. 2016, Sec. 5:
// wind 10 m/s from 90 deg, JONSWAP Hs 3 m Tp 8.5 s from 100 deg with mean drift, current 0.5 m/s
// to 120 deg; sim_host/data/scenarios/paper_condition1_fixed_thrust.toml) with the NORSOK gusts
// off so that the mean environmental force is constant, station keeping at (0 m, 0 m, 30 deg)
// with the firmware PID + allocator on the firmware estimate.
//
// Frames: the bias b_hat is NED; the plant's loads are body [X Y N]; every comparison is made in
// NED with R(psi) of the sample's own heading (truth heading for truth loads, estimated heading
// for the estimator's wind feed-forward). The estimator splits the slowly varying force into the
// wind feed-forward tau_wind (body, from the anemometer) and the bias, so its estimate of the
// environmental force is b_hat + R(psi_hat) tau_wind_hat (= R(psi_hat) tau_env).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "tests/unit/estimation_plant/plant_loop.hpp"

namespace dp::estimation::plant_test {
namespace {

constexpr double kSettle_s = 700.0;  // estimator and loop settled (bias time scale ~ 200 s)
constexpr double kEnd_s = 2500.0;    // averaging window [kSettle_s, kEnd_s] = 1800 s
constexpr double kLfCutoff = 0.2;    // rad/s, truth low-frequency part (waves: 0.30-2.6 rad/s)
constexpr double kWaveLo = 0.4;      // rad/s, wave band for the thrust demand: 0.54 w_p ..
constexpr double kWaveHi = 2.6;      //        3.5 w_p (w_p = 2 pi / 8.5 s = 0.74 rad/s)

struct Means {
  Vector3 applied{Vector3::Zero()};   ///< mean R(psi) (wind + waves + current), NED
  Vector3 reaction{Vector3::Zero()};  ///< mean R(psi) (D(nu) nu + mu): hull reaction, NED
  Vector3 thrust{Vector3::Zero()};    ///< mean R(psi) tau_thrusters, NED
  Vector3 estimate{Vector3::Zero()};  ///< mean b_hat + R(psi_hat) tau_wind_hat, NED
};

Means means(const PlantLoop& loop, double t0) {
  Means m;
  int n = 0;
  for (const Sample& x : loop.samples()) {
    if (x.t_s < t0) {
      continue;
    }
    const Matrix3 r = rotation_ned_from_body(x.eta_true.z());
    m.applied += r * x.env_body;
    m.reaction += r * (x.damping_body + x.memory_body);
    m.thrust += r * x.thrust_body;
    m.estimate += x.bias_ned + rotation_ned_from_body(x.eta_hat.z()) * x.tau_wind_hat;
    ++n;
  }
  m.applied /= n;
  m.reaction /= n;
  m.thrust /= n;
  m.estimate /= n;
  return m;
}

/// Relative error of the horizontal force (N, E) and of the yaw moment.
Eigen::Vector2d rel_error(const Vector3& est, const Vector3& ref) {
  return Eigen::Vector2d{(est - ref).head<2>().norm() / ref.head<2>().norm(),
                         std::fabs(est.z() - ref.z()) / std::fabs(ref.z())};
}

const PlantLoop& filtered_run() {
  static const PlantLoop* loop = [] {
    auto* l = new PlantLoop(LoopOptions{});
    l->run_until(kEnd_s);
    return l;
  }();
  return *loop;
}

// Velocity: the estimate against the low-frequency truth velocity (zero-phase 2nd-order
// Butterworth low-pass at 0.2 rad/s of the plant's body velocity, which carries +-0.5 m/s of
// wave-frequency motion). Bound: RMS <= 0.08 m/s and max <= 0.30 m/s over 700-2500 s (measured
// 0.057 / 0.20 m/s); yaw rate RMS <= 2e-3 rad/s.
TEST(Condition1Waves, VelocityEstimateConverges) {
  const PlantLoop& loop = filtered_run();
  const auto& s = loop.samples();
  std::vector<double> u, v, r;
  for (const Sample& x : s) {
    u.push_back(x.nu_true.x());
    v.push_back(x.nu_true.y());
    r.push_back(x.nu_true.z());
  }
  const auto ul = zero_phase_lowpass(u, kPeriodS, kLfCutoff);
  const auto vl = zero_phase_lowpass(v, kPeriodS, kLfCutoff);
  const auto rl = zero_phase_lowpass(r, kPeriodS, kLfCutoff);
  double sq = 0.0, mx = 0.0, sq_r = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i].t_s < kSettle_s) {
      continue;
    }
    const double e = std::hypot(s[i].nu_hat.x() - ul[i], s[i].nu_hat.y() - vl[i]);
    sq += e * e;
    sq_r += (s[i].nu_hat.z() - rl[i]) * (s[i].nu_hat.z() - rl[i]);
    mx = std::max(mx, e);
    ++n;
  }
  const double rms = std::sqrt(sq / n);
  const double rms_r = std::sqrt(sq_r / n);
  std::printf("velocity error: rms %.4f m/s, max %.4f m/s, yaw rate rms %.2e rad/s\n", rms, mx,
              rms_r);
  RecordProperty("velocity_error_rms_m_s", std::to_string(rms));
  RecordProperty("velocity_error_max_m_s", std::to_string(mx));
  EXPECT_EQ(loop.estimator_failures(), 0);
  EXPECT_LT(rms, 0.08);
  EXPECT_LT(mx, 0.30);
  EXPECT_LT(rms_r, 2e-3);
}

// Bias with waves. Truth: the mean environmental force the vessel's thrusters balance, i.e. minus
// the mean thrust of the plant truth (the vessel holds station: mean acceleration and velocity
// are zero over the 1500 s window). Bound: within 5 % (horizontal force vector, yaw moment);
// measured 1.1 % / 1.8 %. NOT asserted (recorded and printed): the mean of the applied load
// terms the plant reports (wind + first-order and drift waves + current as D(nu)nu - D(nu_r)nu_r):
// 18 % / 9 % off. That sum does not balance the mean thrust in the 6-DOF plant with Hs 3 m
// waves even after subtracting the hull's mean reaction D(nu) nu + mu (non-zero: mean body
// velocities under roll and pitch); the first-order load taken at the moving hull has a mean of
// about (11, -26) kN in this case. A 3-DOF bias estimates what the thrusters must balance; see
// firmware/estimation/README.md. The exact applied-load check is made without waves below.
TEST(Condition1Waves, BiasConvergesToMeanEnvironmentalForce) {
  const Means m = means(filtered_run(), 1000.0);
  const Vector3 balanced = m.applied - m.reaction;
  const Eigen::Vector2d e_bal = rel_error(m.estimate, balanced);
  const Eigen::Vector2d e_thr = rel_error(m.estimate, -m.thrust);
  const Eigen::Vector2d e_app = rel_error(m.estimate, m.applied);
  std::printf(
      "NED means: applied %.0f %.0f %.0f | hull reaction %.0f %.0f %.0f | balanced %.0f %.0f "
      "%.0f | -thrust %.0f %.0f %.0f | estimate %.0f %.0f %.0f\n",
      m.applied.x(), m.applied.y(), m.applied.z(), m.reaction.x(), m.reaction.y(), m.reaction.z(),
      balanced.x(), balanced.y(), balanced.z(), -m.thrust.x(), -m.thrust.y(), -m.thrust.z(),
      m.estimate.x(), m.estimate.y(), m.estimate.z());
  std::printf(
      "rel. error vs balanced %.3f / %.3f, vs -thrust %.3f / %.3f, vs applied %.3f / %.3f\n",
      e_bal.x(), e_bal.y(), e_thr.x(), e_thr.y(), e_app.x(), e_app.y());
  RecordProperty("bias_error_vs_balanced_force", std::to_string(e_bal.x()));
  RecordProperty("bias_error_vs_balanced_yaw", std::to_string(e_bal.y()));
  RecordProperty("bias_error_vs_applied_force", std::to_string(e_app.x()));
  RecordProperty("bias_error_vs_applied_yaw", std::to_string(e_app.y()));
  RecordProperty("bias_error_vs_thrust_force", std::to_string(e_thr.x()));
  RecordProperty("bias_error_vs_thrust_yaw", std::to_string(e_thr.y()));
  EXPECT_LT(e_thr.x(), 0.05);
  EXPECT_LT(e_thr.y(), 0.05);
}

// Without waves (condition 1's wind 10 m/s and current 0.5 m/s, sea state off) the applied load
// is constant and there is no wave-frequency motion: the estimate must be within 5 % of the
// applied environmental load from the truth's loads (wind + current), force vector and yaw moment
// (measured 1.8 % / 2.3 %).
TEST(Condition1NoWaves, BiasConvergesToAppliedEnvironmentalForce) {
  LoopOptions o;
  o.no_waves = true;
  PlantLoop loop(o);
  loop.run_until(1500.0);
  const Means m = means(loop, 700.0);
  const Eigen::Vector2d e = rel_error(m.estimate, m.applied);
  std::printf("no waves: applied %.0f %.0f %.0f estimate %.0f %.0f %.0f rel. error %.3f / %.3f\n",
              m.applied.x(), m.applied.y(), m.applied.z(), m.estimate.x(), m.estimate.y(),
              m.estimate.z(), e.x(), e.y());
  RecordProperty("bias_error_no_waves_force", std::to_string(e.x()));
  RecordProperty("bias_error_no_waves_yaw", std::to_string(e.y()));
  EXPECT_LT(e.x(), 0.05);
  EXPECT_LT(e.y(), 0.05);
}

// Wave filtering: spectral power of the controller's thrust demand in the wave band
// [0.4, 2.6] rad/s, per DOF, with the controller on the estimate versus on the raw measured
// motion (plant truth eta and nu including the wave-frequency motion, noise-free, so the raw case
// is the most favourable one). Goal: power at least 10x smaller (measured about 46x, 54x, 129x;
// RMS amplitude 6.8x, 7.4x, 11x).
TEST(Condition1Waves, WaveFilterCutsWaveBandThrustDemandTenfold) {
  LoopOptions raw_opt;
  raw_opt.use_filter = false;
  PlantLoop raw(raw_opt);
  raw.run_until(kEnd_s);
  const PlantLoop& filt = filtered_run();
  auto power = [](const PlantLoop& l, int dof) {
    std::vector<double> x;
    for (const Sample& s : l.samples()) {
      if (s.t_s >= kSettle_s) {
        x.push_back(s.tau_cmd(dof));
      }
    }
    return band_power(x, kPeriodS, kWaveLo, kWaveHi);
  };
  const char* names[] = {"surge", "sway", "yaw"};
  for (int d = 0; d < 3; ++d) {
    const double ratio = power(raw, d) / power(filt, d);
    std::printf("%s wave-band thrust power raw/filtered %.1f (amplitude %.1f)\n", names[d], ratio,
                std::sqrt(ratio));
    RecordProperty(std::string("wave_band_power_ratio_") + names[d], std::to_string(ratio));
    EXPECT_GT(ratio, 10.0) << names[d];
  }
  EXPECT_EQ(raw.estimator_failures(), 0);
}

}  // namespace
}  // namespace dp::estimation::plant_test
