// Level 1 and the time-domain plant see the same mean loads (issue 17): the plant, with its
// two-time-scale options on (PlantConfig::wave_loads_at_low_frequency_pose,
// low_frequency_viscous_loads), held at station by an ideal controller in the DP-number
// environment, needs on average the thrust that balances Level 1's mean loads: within 2 % per
// axis. An axis whose static load is below 10 % of the resultant is compared against 2 % of
// the resultant (for yaw, of the resultant times L/2): a percentage of nearly nothing is noise.
// Without the options the plant is 9-35 % off in waves (the first-order load at the moving
// hull, cross-flow drag of the wave-frequency velocity, the body-axis mean velocity under roll
// and pitch; sim_host/plant/README.md), which the last test shows.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sim_host/capability/level1.hpp"
#include "sim_host/capability/study_inputs.hpp"
#include "sim_host/plant/plant.hpp"

namespace dp::capability {
namespace {

struct Balance {
  Vector3 predicted = Vector3::Zero();  // thrust balancing Level 1's loads (X N, Y N, N N m)
  Vector3 measured = Vector3::Zero();   // mean applied force in the time domain
};

// Critically damped 2nd-order low-pass (semi-implicit Euler), the controller's view of the LF
// pose (wave-frequency motion filtered out as a DP observer would).
struct LowPass {
  double x = 0.0, v = 0.0;
  double step(double u, double w, double h) {
    v += h * (w * w * (u - x) - 2.0 * w * v);
    x += h * v;
    return x;
  }
};

Balance hold_station(const StudyInputs& in, double dp_number, double direction_deg, bool options,
                     std::uint64_t seed) {
  const Level1Analysis l1(in.hydrodynamics, in.allocator, in.study);
  Balance b;
  b.predicted = l1.demand(dp_number, direction_deg);
  const DpEnvironment e = dp_environment(dp_number);
  plant::PlantConfig c;
  c.vessel = in.hydrodynamics;
  c.seed = seed;
  c.environment.wind.mean_speed_m_s = e.wind_m_s;
  c.environment.wind.from_direction_rad = direction_deg * kRadPerDeg;
  c.environment.sea.spectrum = {plant::WaveSpectrumType::kJonswap, e.hs_m, e.period_s, 3.3};
  c.environment.sea.from_direction_rad = direction_deg * kRadPerDeg;
  c.environment.current.speed_m_s = e.current_m_s;
  c.environment.current.to_direction_rad = direction_deg * kRadPerDeg + kPi;
  c.wave_loads_at_low_frequency_pose = options;
  c.low_frequency_viscous_loads = options;
  plant::Plant plant(c);
  // PID on the low-passed pose, natural frequency 0.04 rad/s, started at the predicted thrust.
  const plant::Matrix6 m = in.hydrodynamics.mass();
  const double mass[3] = {m(0, 0), m(1, 1), m(5, 5)};
  const double wn = 0.04, zeta = 0.8, wf = 0.25, h = 0.05;
  double integ[3] = {b.predicted[0], b.predicted[1], b.predicted[2]};
  LowPass a[3], f[3];
  const double settle_s = 800.0, average_s = 3000.0;
  Vector3 sum = Vector3::Zero();
  long n = 0;
  for (double t = 0.0; t < settle_s + average_s; t += h) {
    const plant::VesselTruth& tr = plant.truth();
    const double pose[3] = {tr.eta[plant::kSurge], tr.eta[plant::kSway],
                            std::remainder(tr.eta[plant::kYaw], 2.0 * kPi)};
    plant::Vector6 tau = plant::Vector6::Zero();
    double u[3];
    for (int i = 0; i < 3; ++i) {
      const double lf = f[i].step(a[i].step(pose[i], wf, h), wf, h);
      const double kp = mass[i] * wn * wn, kd = 2.0 * zeta * mass[i] * wn, ki = kp * wn / 8.0;
      u[i] = integ[i] - kp * lf - kd * f[i].v;
      integ[i] -= ki * lf * h;
    }
    // Heading stays near 0, so NED and body axes agree to first order; rotate anyway.
    const double psi = f[2].x, cs = std::cos(psi), sn = std::sin(psi);
    tau[plant::kSurge] = cs * u[0] + sn * u[1];
    tau[plant::kSway] = -sn * u[0] + cs * u[1];
    tau[plant::kYaw] = u[2];
    plant.set_external_force(tau);
    const plant::StepResult r = plant.step(h);
    if (!r.ok) throw std::runtime_error(r.error);
    if (t >= settle_s) {
      const plant::Vector6& x = plant.truth().tau_external_N;
      sum += Vector3(x[plant::kSurge], x[plant::kSway], x[plant::kYaw]);
      ++n;
    }
  }
  b.measured = sum / static_cast<double>(n);
  return b;
}

StudyInputs paper_ship() {
  auto r = load_study_inputs(std::string(DP_CAPABILITY_STUDY_DIR) + "/paper_ship_76m.toml");
  if (!r.ok()) throw std::runtime_error(r.error().message());
  return std::move(r).value();
}

// The largest per-axis error as a fraction of its reference (see the file comment).
double worst_error(const Balance& b, double length_m, std::string& report) {
  const double resultant = std::hypot(b.predicted[0], b.predicted[1]);
  const double ref[3] = {std::max(std::abs(b.predicted[0]), 0.1 * resultant),
                         std::max(std::abs(b.predicted[1]), 0.1 * resultant),
                         std::max(std::abs(b.predicted[2]), 0.1 * resultant * 0.5 * length_m)};
  double worst = 0.0;
  const char* names[3] = {"X", "Y", "N"};
  for (int i = 0; i < 3; ++i) {
    const double e = std::abs(b.measured[i] - b.predicted[i]) / ref[i];
    worst = std::max(worst, e);
    report += std::string(names[i]) + " predicted " + std::to_string(b.predicted[i] * 1e-3) +
              " k measured " + std::to_string(b.measured[i] * 1e-3) + " k (" +
              std::to_string(100.0 * e) + " %); ";
  }
  return worst;
}

TEST(LoadBalance, TimeDomainMeanThrustBalancesLevel1LoadsWithTheTwoTimeScaleOptions) {
  const StudyInputs in = paper_ship();
  for (const double dir : {45.0, 90.0, 135.0}) {
    const Balance b = hold_station(in, 5.0, dir, true, 3);
    std::string report;
    EXPECT_LE(worst_error(b, in.hydrodynamics.length_m, report), 0.02)
        << "DP 5 from " << dir << " deg: " << report;
    std::printf("DP 5 from %.0f deg: %s\n", dir, report.c_str());
  }
}

TEST(LoadBalance, WithoutTheOptionsTheWaveFrequencyMotionAddsMeanLoads) {
  const StudyInputs in = paper_ship();
  const Balance b = hold_station(in, 5.0, 90.0, false, 3);
  std::string report;
  EXPECT_GT(worst_error(b, in.hydrodynamics.length_m, report), 0.05) << report;
  std::printf("DP 5 from 90 deg, options off: %s\n", report.c_str());
}

}  // namespace
}  // namespace dp::capability
