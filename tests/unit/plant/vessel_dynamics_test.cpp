// Validation of the 6-DOF unified model against physics and the paper's Table 2 model.
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <sstream>

#include "plant_test_support.hpp"
#include "sim_host/plant/environment/wind_field.hpp"
#include "sim_host/plant/io/json_fields.hpp"
#include "sim_host/plant/kinematics/euler_kinematics.hpp"

namespace dp::plant {
namespace {

using test::bare_config;

std::string sci(double v) {
  std::ostringstream s;
  s << std::scientific << std::setprecision(3) << v;
  return s.str();
}

TEST(VesselDynamics, AtRestWithoutEnvironmentOrThrustStaysAtRest) {
  Plant plant(bare_config());
  for (int k = 0; k < 6000; ++k) ASSERT_TRUE(plant.step(kDefaultStepS).ok);  // 300 s
  EXPECT_LT(plant.truth().eta.norm(), 1e-12);
  EXPECT_LT(plant.truth().nu.norm(), 1e-12);
  EXPECT_LT(plant.state().norm(), 1e-12);
}

// From an initial velocity in all six DOF: the mechanical energy 0.5 nu^T M nu + 0.5 eta^T G eta
// never grows (beyond the small kinematic coupling of eta^T G (J - I) nu) and decays to zero;
// the energy taken by the memory term, int nu_r^T mu dt from x = 0, is never negative.
TEST(VesselDynamics, EnergyDecaysAndFluidMemoryIsPassive) {
  PlantConfig c = bare_config();
  c.initial.nu << 1.0, 0.5, 0.3, 0.03, 0.01, 0.01;
  Plant plant(c);
  const double e0 = test::mechanical_energy_J(plant);
  double memory_work_J = 0.0, min_memory_work_J = 0.0, max_energy_J = e0;
  double prev_power = plant.truth().nu_r.dot(plant.truth().memory_N);
  const double h = kDefaultStepS;
  for (int k = 0; k < 24000; ++k) {  // 1200 s
    ASSERT_TRUE(plant.step(h).ok);
    const double power = plant.truth().nu_r.dot(plant.truth().memory_N);
    memory_work_J += 0.5 * h * (prev_power + power);
    prev_power = power;
    min_memory_work_J = std::min(min_memory_work_J, memory_work_J);
    max_energy_J = std::max(max_energy_J, test::mechanical_energy_J(plant));
  }
  const double e_end = test::mechanical_energy_J(plant);
  RecordProperty("energy_ratio_end", sci(e_end / e0));
  RecordProperty("max_energy_ratio", sci(max_energy_J / e0));
  RecordProperty("min_memory_work_J", sci(min_memory_work_J));
  RecordProperty("memory_work_total_over_e0", sci(memory_work_J / e0));
  EXPECT_LT(e_end, 1e-3 * e0);
  EXPECT_LT(max_energy_J, 1.001 * e0);
  EXPECT_GE(min_memory_work_J, -1e-9 * e0);
  EXPECT_GT(memory_work_J, 0.0);
}

// Only a current: the vessel ends up moving with the water; nu_r -> 0 and eta_dot -> v_c.
TEST(VesselDynamics, CurrentOnlyVesselDriftsWithCurrent) {
  PlantConfig c = bare_config();
  c.environment.current.speed_m_s = 0.5;
  c.environment.current.to_direction_rad = 120.0 * kRadPerDeg;
  Plant plant(c);
  for (int k = 0; k < 40000; ++k) ASSERT_TRUE(plant.step(kDefaultStepS).ok);  // 2000 s
  const auto& t = plant.truth();
  const Vector3 v_ned = rotation_zyx(t.eta.tail<3>()) * t.nu.head<3>();
  EXPECT_LT(t.nu_r.head<3>().norm(), 1e-3);
  EXPECT_LT(std::abs(t.nu_r[kYaw]), 1e-6);
  EXPECT_LT((v_ned - t.current_ned_m_s).norm(), 1e-3);
  EXPECT_NEAR(std::atan2(v_ned[1], v_ned[0]) * kDegPerRad, 120.0, 0.5);
}

// Steady heel under a constant beam wind equals K_wind / G44. Sway force and yaw moment of the
// wind are balanced by an external force (as DP would hold the vessel), so the wind angle stays
// at 90 deg and the roll balance is G44 phi = K_wind.
TEST(VesselDynamics, SteadyHeelUnderBeamWindMatchesRollStiffness) {
  PlantConfig c = bare_config();
  c.environment.wind.mean_speed_m_s = 20.0;
  c.environment.wind.from_direction_rad = 90.0 * kRadPerDeg;
  Plant plant(c);
  const Vector3 air_body(0.0, -20.0, 0.0);  // from starboard, vessel heading north
  const Vector6 wind = blendermann_wind_loads(c.vessel.wind, air_body);
  ASSERT_LT(wind[kSway], 0.0);
  ASSERT_LT(wind[kRoll], 0.0);  // heels to port, away from the wind
  Vector6 hold = -wind;
  hold[kRoll] = 0.0;
  hold[kHeave] = 0.0;
  hold[kPitch] = 0.0;
  plant.set_external_force(hold);
  for (int k = 0; k < 12000; ++k) ASSERT_TRUE(plant.step(kDefaultStepS).ok);  // 600 s
  const double expected = wind[kRoll] / c.vessel.restoring(kRoll, kRoll);
  const double heel = plant.truth().eta[kRoll];
  RecordProperty("heel_deg", std::to_string(heel * kDegPerRad));
  RecordProperty("expected_heel_deg", std::to_string(expected * kDegPerRad));
  EXPECT_NEAR(heel, expected, 0.01 * std::abs(expected));
  EXPECT_LT(plant.truth().nu.norm(), 1e-4);
}

// The paper's Table 2 3-DOF model M nu_dot + D nu = tau, integrated alongside.
struct Table2Model {
  Eigen::Matrix3d m, d;
  Eigen::Vector3d nu = Eigen::Vector3d::Zero();
  void step(const Eigen::Vector3d& tau, double h) {
    const Eigen::Matrix3d mi = m.inverse();
    auto f = [&](const Eigen::Vector3d& x) -> Eigen::Vector3d { return mi * (tau - d * x); };
    const Eigen::Vector3d k1 = f(nu), k2 = f(nu + 0.5 * h * k1), k3 = f(nu + 0.5 * h * k2),
                          k4 = f(nu + h * k3);
    nu += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
};

Table2Model table2() {
  const io::Json t2 = io::parse_json_file(test::kTable2File);
  Table2Model m;
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) {
      m.m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = t2["M"][i][j];
      m.d(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = t2["D"][i][j];
    }
  }
  return m;
}

Eigen::Vector3d horizontal(const Vector6& nu) {
  return {nu[kSurge], nu[kSway], nu[kYaw]};
}

// Time to reach 63.2 % of the final value of one component of a step response.
double rise_time_s(const std::vector<double>& x, double h) {
  const double target = 0.632 * x.back();
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (std::abs(x[k]) >= std::abs(target)) return static_cast<double>(k) * h;
  }
  return -1.0;
}

// Constant-force step responses (linear regime: speeds below 0.2 m/s, where the quadratic and
// cross-flow terms are below 5 % of the linear damping): open-loop time constants and steady
// velocities within 10 % of the Table 2 model.
class Table2StepResponse : public ::testing::TestWithParam<int> {};

TEST_P(Table2StepResponse, TimeConstantsAndSteadyVelocitiesWithin10Percent) {
  const int axis = GetParam();  // 0 surge, 1 sway, 2 yaw
  const Eigen::Vector3d tau_h = axis == 0   ? Eigen::Vector3d(1.0e4, 0.0, 0.0)
                                : axis == 1 ? Eigen::Vector3d(0.0, 5.0e3, 0.0)
                                            : Eigen::Vector3d(0.0, 0.0, 2.0e5);
  Plant plant(bare_config());
  Vector6 tau = Vector6::Zero();
  tau[kSurge] = tau_h[0];
  tau[kSway] = tau_h[1];
  tau[kYaw] = tau_h[2];
  plant.set_external_force(tau);
  Table2Model ref = table2();
  const double h = kDefaultStepS;
  const int steps = axis == 0 ? 20000 : 8000;  // 1000 s (surge T = 106 s) or 400 s
  const int dominant = axis;
  std::vector<double> sim, model;
  double worst = 0.0;
  const Eigen::Vector3d steady = ref.d.inverse() * tau_h;
  for (int k = 0; k < steps; ++k) {
    ASSERT_TRUE(plant.step(h).ok);
    ref.step(tau_h, h);
    const Eigen::Vector3d v = horizontal(plant.truth().nu);
    sim.push_back(v[dominant]);
    model.push_back(ref.nu[dominant]);
    for (int i = 0; i < 3; ++i) {
      if (std::abs(steady[i]) > 1e-12) {
        worst = std::max(worst, std::abs(v[i] - ref.nu[i]) / std::abs(steady[i]));
      }
    }
  }
  const Eigen::Vector3d v_end = horizontal(plant.truth().nu);
  for (int i = 0; i < 3; ++i) {
    if (std::abs(steady[i]) > 1e-12) {
      EXPECT_NEAR(v_end[i], steady[i], 0.10 * std::abs(steady[i])) << "steady component " << i;
    }
  }
  const double t_sim = rise_time_s(sim, h), t_ref = rise_time_s(model, h);
  RecordProperty("rise_time_sim_s", std::to_string(t_sim));
  RecordProperty("rise_time_table2_s", std::to_string(t_ref));
  RecordProperty("worst_curve_deviation", std::to_string(worst));
  EXPECT_NEAR(t_sim, t_ref, 0.10 * t_ref);
  // Whole response curves agree to 10 % of the steady value at all times.
  EXPECT_LT(worst, 0.10);
  if (axis == 0) {
    EXPECT_NEAR(t_ref, 5.3122e6 / 5.0242e4, 2.0);  // surge T = m11 / d11
  }
}

INSTANTIATE_TEST_SUITE_P(Axes, Table2StepResponse, ::testing::Values(0, 1, 2));

TEST(VesselDynamics, PitchAtNinetyDegreesStopsThePlantWithClearError) {
  PlantConfig c = bare_config();
  c.initial.eta[kPitch] = 0.5 * kPi;
  Plant plant(c);
  const auto r = plant.step(kDefaultStepS);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("singularity"), std::string::npos) << r.error;
  EXPECT_FALSE(plant.step(kDefaultStepS).ok);  // stays stopped
}

TEST(VesselDynamics, SameSeedSameRunDifferentSeedDifferentRun) {
  auto run = [](std::uint64_t seed) {
    PlantConfig c = bare_config();
    c.seed = seed;
    c.environment.sea.spectrum = {WaveSpectrumType::kJonswap, 2.0, 8.0, 3.3};
    c.environment.wind.mean_speed_m_s = 10.0;
    c.environment.wind.gust = GustSpectrum::kNorsok;
    Plant p(c);
    for (int k = 0; k < 400; ++k) (void)p.step(kDefaultStepS);
    return p.truth().eta;
  };
  EXPECT_EQ(run(3), run(3));
  EXPECT_GT((run(3) - run(4)).norm(), 1e-6);
}

}  // namespace
}  // namespace dp::plant
