#include "firmware/allocation/allocator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/LU>

#include "firmware/math/angles.hpp"
#include "firmware/vessel/default_vessel.hpp"

namespace {

using dp::Status;
using dp::Vector3;
using dp::allocation::AllocationOutput;
using dp::allocation::AllocatorConfig;
using dp::allocation::ForbiddenSector;
using dp::allocation::ThrustAllocator;
using dp::allocation::ThrusterConfig;
using dp::allocation::ThrusterType;

constexpr double kPi = std::numbers::pi;
// Indices in firmware/config/vessels/paper_ship_76m/thrusters.json.
constexpr std::size_t kBowTunnel1 = 0;
constexpr std::size_t kBowAzimuth = 4;
constexpr std::size_t kMainPort = 5;
constexpr std::size_t kMainStarboard = 6;

AllocatorConfig paper_config() {
  AllocatorConfig c;
  EXPECT_EQ(dp::vessel::default_vessel_allocator_config(c), Status::kOk);
  return c;
}

/// The paper layout with every unit failing alone (no switchboards): the single-failure cases.
AllocatorConfig singles_config() {
  AllocatorConfig c = paper_config();
  for (ThrusterConfig& t : c.thrusters) {
    t.failure_group = 0U;
  }
  return c;
}

AllocationOutput run(ThrustAllocator& a, const Vector3& tau, int steps) {
  AllocationOutput out;
  for (int k = 0; k < steps; ++k) {
    EXPECT_EQ(a.step(tau, out), Status::kOk);
  }
  return out;
}

// Issue 12: a barely used azimuth keeps its angle (allocation.json azimuth_hold_ratio), where
// without the hold it turns after every small change of the demand; every step still attains
// the demand exactly (the others take what it gave).
TEST(Allocator, ABarelyUsedAzimuthKeepsItsAngle) {
  AllocatorConfig held_cfg = paper_config();
  ASSERT_GT(held_cfg.azimuth_hold_ratio, 0.0) << "the package holds";
  AllocatorConfig free_cfg = held_cfg;
  free_cfg.azimuth_hold_ratio = 0.0;
  ThrustAllocator held;
  ThrustAllocator free;
  ASSERT_EQ(held.init(held_cfg), Status::kOk);
  ASSERT_EQ(free.init(free_cfg), Status::kOk);
  double travel_held = 0.0;
  double travel_free = 0.0;
  double prev_held = 0.0;
  double prev_free = 0.0;
  int unattained = 0;
  for (int k = 0; k < 1200; ++k) {  // 120 s of a small demand that wanders (station keeping)
    const double t = 0.1 * k;
    const Vector3 tau{4.0e4 + 2.0e4 * std::sin(0.21 * t), 3.0e4 * std::sin(0.13 * t + 1.0),
                      2.0e5 * std::sin(0.17 * t + 2.0)};
    AllocationOutput oh;
    AllocationOutput of;
    ASSERT_EQ(held.step(tau, oh), Status::kOk);
    ASSERT_EQ(free.step(tau, of), Status::kOk);
    if (k >= 100) {  // after the start-up ramp
      travel_held += std::fabs(dp::wrap_to_pi(oh.commands[kBowAzimuth].direction_rad - prev_held));
      travel_free += std::fabs(dp::wrap_to_pi(of.commands[kBowAzimuth].direction_rad - prev_free));
      unattained += oh.attainable ? 0 : 1;
    }
    prev_held = oh.commands[kBowAzimuth].direction_rad;
    prev_free = of.commands[kBowAzimuth].direction_rad;
  }
  std::printf("bow azimuth travel over 110 s: %.0f deg held, %.0f deg without the hold\n",
              travel_held * 180.0 / kPi, travel_free * 180.0 / kPi);
  EXPECT_GT(travel_free, 1.0);  // about a turn: the case the hold is for
  EXPECT_LT(travel_held, 0.2 * travel_free);
  EXPECT_EQ(unattained, 0);
  EXPECT_GT(held.counters().azimuth_held_steps.value(), 500U);
  EXPECT_EQ(free.counters().azimuth_held_steps.value(), 0U);
}

// ... but not when holding it would leave the demand short: with the bow tunnels out, the
// azimuth is the only bow unit, and a sway demand at the bow turns it.
TEST(Allocator, AHeldAzimuthTurnsWhenItIsNeeded) {
  const AllocatorConfig c = paper_config();
  ThrustAllocator a;
  ASSERT_EQ(a.init(c), Status::kOk);
  ASSERT_EQ(a.set_available(kBowTunnel1, false), Status::kOk);
  ASSERT_EQ(a.set_available(kBowTunnel1 + 1U, false), Status::kOk);
  const double start = run(a, Vector3{5.0e4, 0.0, 0.0}, 50).commands[kBowAzimuth].direction_rad;
  const AllocationOutput out = run(a, Vector3{0.0, 8.0e4, 3.0e6}, 300);
  EXPECT_GT(std::fabs(dp::wrap_to_pi(out.commands[kBowAzimuth].direction_rad - start)), 0.5);
  EXPECT_TRUE(out.attainable);
  EXPECT_GT(a.counters().azimuth_hold_refused.value(), 0U);
}

// A redundant pair's standby takes the other's last commands at its takeover (issue 12/13):
// the next step starts from them, rate limits and all.
TEST(Allocator, SeededStateIsWhereTheNextStepStarts) {
  const AllocatorConfig c = paper_config();
  ThrustAllocator a;
  ASSERT_EQ(a.init(c), Status::kOk);
  ASSERT_EQ(a.seed(kMainPort, 3.0e5, 0.0), Status::kOk);
  ASSERT_EQ(a.seed(kBowAzimuth, 1.0e5, 1.0), Status::kOk);
  AllocationOutput out;
  ASSERT_EQ(a.step(Vector3::Zero(), out), Status::kOk);
  const ThrusterConfig& main = c.thrusters[kMainPort];
  EXPECT_NEAR(out.commands[kMainPort].thrust_N, 3.0e5 - main.rate_N_per_s * c.period_s, 1.0)
      << "one rate-limited step down from the seed";
  EXPECT_NEAR(out.commands[kBowAzimuth].direction_rad, 1.0,
              c.thrusters[kBowAzimuth].slew_rad_per_s * c.period_s + 1e-9);
  // An angle inside the forbidden sector is not taken; a bad index or value is refused.
  const ForbiddenSector& sec = c.thrusters[kBowAzimuth].sectors[0];
  ASSERT_EQ(a.seed(kBowAzimuth, 0.0, sec.start_rad + 0.01), Status::kOk);
  ASSERT_EQ(a.step(Vector3::Zero(), out), Status::kOk);
  EXPECT_NEAR(out.commands[kBowAzimuth].direction_rad, 1.0, 0.1);
  EXPECT_EQ(a.seed(c.thruster_count, 0.0, 0.0), Status::kInvalidArgument);
  EXPECT_EQ(a.seed(kMainPort, std::nan(""), 0.0), Status::kInvalidArgument);
}

TEST(Allocator, DataFileGivesValidConfig) {
  const AllocatorConfig c = paper_config();
  ASSERT_EQ(c.thruster_count, 7U);
  EXPECT_EQ(c.thrusters[kBowAzimuth].type, ThrusterType::kAzimuth);
  EXPECT_EQ(c.thrusters[kMainPort].type, ThrusterType::kMainPropeller);
  EXPECT_EQ(c.thrusters[kBowTunnel1].type, ThrusterType::kTunnel);
  EXPECT_EQ(c.thrusters[kBowAzimuth].sector_count, 1U);
  EXPECT_DOUBLE_EQ(c.normalisation.x(), 1.0e6);  // paper Table 3
  ThrustAllocator a;
  EXPECT_EQ(a.init(c), Status::kOk);
  // 7 thrusters at 10 Hz, 1 s consequence period: one case per step covers all in 0.7 s.
  EXPECT_EQ(a.cases_per_step(), 1U);
}

TEST(Allocator, InitRejectsInvalidConfigs) {
  const AllocatorConfig good = paper_config();
  ThrustAllocator a;
  AllocatorConfig c = good;
  c.thruster_count = 0;
  EXPECT_EQ(a.init(c), Status::kInvalidArgument);
  c = good;
  c.thrusters[kBowAzimuth].min_thrust_N = -1.0;  // azimuths are unidirectional
  EXPECT_EQ(a.init(c), Status::kInvalidArgument);
  c = good;
  c.thrusters[kMainPort].rate_N_per_s = 0.0;
  EXPECT_EQ(a.init(c), Status::kInvalidArgument);
  c = good;
  c.thrusters[kBowAzimuth].direction_rad = kPi;  // starts inside its forbidden sector
  EXPECT_EQ(a.init(c), Status::kInvalidArgument);
  c = good;
  c.thrusters[kBowTunnel1].max_thrust_N = std::nan("");
  EXPECT_EQ(a.init(c), Status::kInvalidArgument);
  c = good;
  c.consequence_period_s = 0.01;
  EXPECT_EQ(a.init(c), Status::kInvalidArgument);
  EXPECT_FALSE(a.initialised());
  AllocationOutput out;
  EXPECT_EQ(a.step(Vector3::Zero(), out), Status::kNotInitialised);
}

// Every corner of the paper's Table-3 box (+-1000 kN, +-300 kN, +-7620 kN m) is attainable by
// the default layout in steady state, and reached exactly through step() once the azimuth has
// slewed and the thrusts have ramped.
TEST(Allocator, TableThreeBoxIsAttainable) {
  const AllocatorConfig c = paper_config();
  double worst_steady = 0.0;
  double worst_step = 0.0;
  for (int corner = 0; corner < 8; ++corner) {
    const Vector3 tau{(corner & 1) ? 1.0e6 : -1.0e6, (corner & 2) ? 3.0e5 : -3.0e5,
                      (corner & 4) ? 7.62e6 : -7.62e6};
    ThrustAllocator a;
    ASSERT_EQ(a.init(c), Status::kOk);
    worst_steady = std::max(worst_steady, a.steady_state_residual(tau, dp::kMaxThrusters));
    const AllocationOutput out = run(a, tau, 300);  // 30 s: 180 deg slew takes 15 s
    worst_step = std::max(worst_step, out.relative_residual);
    EXPECT_TRUE(out.attainable) << "corner " << corner << " residual " << out.relative_residual;
  }
  EXPECT_LT(worst_steady, 1e-6);
  EXPECT_LT(worst_step, 1e-6);
  RecordProperty("worst_corner_relative_residual", std::to_string(worst_step));
}

// Attainable demands are reproduced exactly (relative residual < 1e-6), over random demands
// inside 80 % of the Table-3 box, each held for 30 s.
TEST(Allocator, AttainableDemandsReproducedExactly) {
  ThrustAllocator a;
  ASSERT_EQ(a.init(paper_config()), Status::kOk);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.8, 0.8);
  double worst = 0.0;
  int max_iter = 0;
  for (int k = 0; k < 40; ++k) {
    const Vector3 tau{u(rng) * 1.0e6, u(rng) * 3.0e5, u(rng) * 7.62e6};
    AllocationOutput out;
    for (int s = 0; s < 300; ++s) {
      ASSERT_EQ(a.step(tau, out), Status::kOk);
      max_iter = std::max(max_iter, out.iterations);
    }
    worst = std::max(worst, out.relative_residual);
    EXPECT_TRUE(out.attainable) << k << " " << out.relative_residual;
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_LE(max_iter, 30);
  EXPECT_EQ(a.counters().iteration_limit.value(), 0U);
}

// Minimum power: for fixed thrusters away from their limits the result equals the weighted
// pseudo-inverse W^-1 B^T (B W^-1 B^T)^-1 tau with W = diag(P_i / Tmax_i^2) (Fossen 2021,
// Sec. 11.2.2, unconstrained allocation).
TEST(Allocator, MinimumPowerWhenUnconstrained) {
  AllocatorConfig c = paper_config();
  c.thrusters[kBowAzimuth] = c.thrusters[kBowTunnel1];  // 7 fixed thrusters
  c.thrusters[kBowAzimuth].x_m = 22.0;
  c.thrusters[kBowAzimuth].direction_rad = 0.3;
  ThrustAllocator a;
  ASSERT_EQ(a.init(c), Status::kOk);
  const Vector3 tau{1.5e5, -4.0e4, 1.2e6};
  const AllocationOutput out = run(a, tau, 50);
  Eigen::Matrix<double, 3, 7> b;
  Eigen::Matrix<double, 7, 7> winv = Eigen::Matrix<double, 7, 7>::Zero();
  for (Eigen::Index i = 0; i < 7; ++i) {
    const ThrusterConfig& t = c.thrusters[static_cast<std::size_t>(i)];
    const double cs = std::cos(t.direction_rad);
    const double sn = std::sin(t.direction_rad);
    b.col(i) = Vector3{cs, sn, t.x_m * sn - t.y_m * cs};
    winv(i, i) = t.max_thrust_N * t.max_thrust_N / t.rated_power_W;
  }
  const Eigen::Matrix<double, 7, 1> f_ref =
      winv * b.transpose() * (b * winv * b.transpose()).inverse() * tau;
  for (Eigen::Index i = 0; i < 7; ++i) {
    EXPECT_NEAR(out.commands[static_cast<std::size_t>(i)].thrust_N, f_ref(i), 1e-6 * 1e6);
  }
  EXPECT_LT(out.relative_residual, 1e-6);
}

// Over random demand sequences (including unattainable ones up to 2x Table 3, and demand steps
// every 0.1-3 s), no thrust, thrust rate, slew rate or forbidden sector is ever violated.
TEST(Allocator, LimitsAndRatesNeverExceededOverRandomDemands) {
  const AllocatorConfig c = paper_config();
  ThrustAllocator a;
  ASSERT_EQ(a.init(c), Status::kOk);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  std::uniform_int_distribution<int> hold(1, 30);
  AllocationOutput prev;
  for (std::size_t i = 0; i < c.thruster_count; ++i) {
    prev.commands[i] = {0.0, std::remainder(c.thrusters[i].direction_rad, 2.0 * kPi)};
  }
  Vector3 tau = Vector3::Zero();
  int left = 0;
  double max_rate_use = 0.0;
  double max_slew_use = 0.0;
  constexpr double kTol = 1e-9;
  for (int k = 0; k < 6000; ++k) {
    if (left-- <= 0) {
      tau = Vector3{u(rng) * 1.0e6, u(rng) * 3.0e5, u(rng) * 7.62e6};
      left = hold(rng);
    }
    AllocationOutput out;
    ASSERT_EQ(a.step(tau, out), Status::kOk);
    for (std::size_t i = 0; i < c.thruster_count; ++i) {
      const ThrusterConfig& t = c.thrusters[i];
      const double f = out.commands[i].thrust_N;
      ASSERT_GE(f, t.min_thrust_N - kTol) << i;
      ASSERT_LE(f, t.max_thrust_N + kTol) << i;
      const double rate = std::fabs(f - prev.commands[i].thrust_N) / (t.rate_N_per_s * c.period_s);
      ASSERT_LE(rate, 1.0 + 1e-9) << i;
      max_rate_use = std::max(max_rate_use, rate);
      if (t.type == ThrusterType::kAzimuth) {
        const double da = std::fabs(
            dp::wrap_to_pi(out.commands[i].direction_rad - prev.commands[i].direction_rad));
        const double slew = da / (t.slew_rad_per_s * c.period_s);
        ASSERT_LE(slew, 1.0 + 1e-9);
        max_slew_use = std::max(max_slew_use, slew);
        for (std::size_t s = 0; s < t.sector_count; ++s) {
          const double width =
              std::fmod(t.sectors[s].end_rad - t.sectors[s].start_rad + 4 * kPi, 2 * kPi);
          const double into =
              std::fmod(out.commands[i].direction_rad - t.sectors[s].start_rad + 4 * kPi, 2 * kPi);
          ASSERT_GT(into, width) << "azimuth inside its forbidden sector at step " << k;
        }
      } else {
        ASSERT_EQ(out.commands[i].direction_rad, t.direction_rad);
      }
    }
    prev = out;
  }
  // The sequence really drives the limits.
  EXPECT_GT(max_rate_use, 0.99);
  EXPECT_GT(max_slew_use, 0.99);
  EXPECT_GT(a.counters().unattainable_steps.value(), 100U);
}

// A demand at 185 deg for the bow azimuth is inside its 170-190 deg sector: it must turn the short
// way (negative), never enter the sector, and park at its edge (190 deg = -170 deg).
TEST(Allocator, AzimuthStaysOutOfForbiddenSector) {
  AllocatorConfig c = paper_config();
  for (std::size_t i = 0; i < c.thruster_count; ++i) {
    if (i != kBowAzimuth) {
      c.thrusters[i].max_thrust_N = 1.0;  // practically only the azimuth acts
    }
  }
  ThrustAllocator a;
  ASSERT_EQ(a.init(c), Status::kOk);
  const auto& sec = c.thrusters[kBowAzimuth].sectors[0];
  AllocationOutput out;
  for (int k = 0; k < 400; ++k) {
    const double dir = 185.0 * dp::kRadPerDeg;
    const double x_m = c.thrusters[kBowAzimuth].x_m;
    const Vector3 tau{2.0e5 * std::cos(dir), 2.0e5 * std::sin(dir), 2.0e5 * x_m * std::sin(dir)};
    ASSERT_EQ(a.step(tau, out), Status::kOk);
    const double ang = std::fmod(out.commands[kBowAzimuth].direction_rad + 2 * kPi, 2 * kPi);
    ASSERT_FALSE(ang > sec.start_rad + 1e-12 && ang < sec.end_rad - 1e-12) << k;
  }
  // Parked at the sector edge, pushing as close to the demand as allowed.
  EXPECT_NEAR(out.commands[kBowAzimuth].direction_rad, sec.end_rad - 2.0 * kPi, 1e-6);
  EXPECT_GT(out.commands[kBowAzimuth].thrust_N, 1.0e5);  // weighted least squares at the edge
}

// A failed thruster is commanded to 0 N in the very next step and the others take over; the
// demand is reproduced exactly again once they have ramped.
TEST(Allocator, ReallocatesAfterThrusterFailure) {
  ThrustAllocator a;
  ASSERT_EQ(a.init(paper_config()), Status::kOk);
  const Vector3 tau{4.0e5, 1.0e5, 2.0e6};
  AllocationOutput out = run(a, tau, 200);
  ASSERT_TRUE(out.attainable);
  ASSERT_GT(out.commands[kMainPort].thrust_N, 1.0e4);
  ASSERT_EQ(a.set_available(kMainPort, false), Status::kOk);
  ASSERT_EQ(a.step(tau, out), Status::kOk);
  EXPECT_EQ(out.commands[kMainPort].thrust_N, 0.0);  // within one control cycle
  int steps = 1;
  while (!out.attainable && steps < 300) {
    ASSERT_EQ(a.step(tau, out), Status::kOk);
    EXPECT_EQ(out.commands[kMainPort].thrust_N, 0.0);
    ++steps;
  }
  EXPECT_TRUE(out.attainable);
  EXPECT_LT(out.relative_residual, 1e-6);
  EXPECT_LE(steps, 100);  // 10 s: the remaining main has to ramp about +400 kN at 110 kN/s
  EXPECT_EQ(a.counters().thruster_removals.value(), 1U);
  RecordProperty("steps_to_reallocate", steps);
  EXPECT_EQ(a.set_available(99, false), Status::kInvalidArgument);
}

// Unattainable demand: heading first. Surge demand far beyond capacity together with a yaw
// moment: the yaw moment is delivered (0.1 % of Table 3), surge takes the shortfall.
TEST(Allocator, PriorityPolicyKeepsHeadingFirst) {
  ThrustAllocator a;
  ASSERT_EQ(a.init(paper_config()), Status::kOk);
  const Vector3 tau{3.0e6, 0.0, 6.0e6};
  const AllocationOutput out = run(a, tau, 300);
  EXPECT_FALSE(out.attainable);
  EXPECT_NEAR(out.achieved.z(), tau.z(), 1e-3 * 7.62e6);
  EXPECT_NEAR(out.achieved.y(), 0.0, 1e-3 * 3.0e5);  // Sway costs nothing to keep: kept too.
  EXPECT_LT(out.achieved.x(), 1.5e6);
  EXPECT_GT(out.achieved.x(), 9.0e5);  // surge still gets what is left
  EXPECT_GT(a.counters().unattainable_steps.value(), 0U);
}

TEST(Allocator, NonFiniteDemandRejectedAndCounted) {
  ThrustAllocator a;
  ASSERT_EQ(a.init(paper_config()), Status::kOk);
  AllocationOutput out;
  EXPECT_EQ(a.step(Vector3{std::nan(""), 0.0, 0.0}, out), Status::kNotFinite);
  EXPECT_EQ(a.counters().rejected_demands.value(), 1U);
}

// Consequence analysis, case built to pass: a moderate demand stays attainable after any single
// failure; the sweep completes within 1 s and no alarm is raised.
TEST(Allocator, ConsequenceAnalysisPassesForModerateDemand) {
  ThrustAllocator a;
  ASSERT_EQ(a.init(paper_config()), Status::kOk);
  const Vector3 tau{2.0e5, 5.0e4, 1.0e6};
  (void)run(a, tau, 10);  // 10 steps = 1 s at 10 Hz
  EXPECT_TRUE(a.consequence_sweep_complete());
  EXPECT_FALSE(a.consequence_alarm());
  (void)run(a, tau, 100);
  EXPECT_FALSE(a.consequence_alarm());
  EXPECT_EQ(a.counters().consequence_alarms.value(), 0U);
}

// Case built to fail: 1000 kN ahead needs both mains (2 x 550 kN) or one main plus the bow
// azimuth (550 + 300 = 850 kN < 1000 kN): losing a main makes it unattainable, losing a tunnel
// does not. The demand itself is attainable, so only the consequence alarm fires.
TEST(Allocator, ConsequenceAlarmWhenSingleFailureLosesPosition) {
  ThrustAllocator a;
  ASSERT_EQ(a.init(singles_config()), Status::kOk);
  const Vector3 tau{1.0e6, 0.0, 0.0};
  AllocationOutput out = run(a, tau, 10);
  EXPECT_TRUE(a.consequence_sweep_complete());  // within 1 s
  EXPECT_TRUE(a.consequence_alarm());
  out = run(a, tau, 60);  // the mains need 5 s to ramp to 550 kN
  EXPECT_TRUE(out.attainable);
  EXPECT_TRUE(a.consequence_alarm());
  EXPECT_FALSE(a.case_attainable(kMainPort));
  EXPECT_TRUE(a.case_attainable(kBowTunnel1));
  EXPECT_EQ(a.counters().consequence_alarms.value(), 1U);
  // Demand reduced below the single-failure capability: the alarm clears within a second.
  (void)run(a, Vector3{7.0e5, 0.0, 0.0}, 10);
  EXPECT_FALSE(a.consequence_alarm());
}

// Failure groups (issue 13): 1000 kN ahead with 700 kN is fine after any single failure (one
// main and the bow azimuth give 850 kN), but not when both mains hang on one switchboard: the
// worst-case failure of that group loses the demand, and the case of each main says so; a
// tunnel's case is unchanged.
TEST(Allocator, AFailureGroupFailsTogetherInTheConsequenceAnalysis) {
  const Vector3 tau{7.0e5, 0.0, 0.0};
  {
    ThrustAllocator a;
    ASSERT_EQ(a.init(singles_config()), Status::kOk);
    (void)run(a, tau, 80);
    EXPECT_FALSE(a.consequence_alarm()) << "no groups: every single failure holds";
  }
  AllocatorConfig c = singles_config();
  c.thrusters[kMainPort].failure_group = 1U;
  c.thrusters[kMainStarboard].failure_group = 1U;
  ThrustAllocator a;
  ASSERT_EQ(a.init(c), Status::kOk);
  const AllocationOutput out = run(a, tau, 80);
  EXPECT_TRUE(out.attainable) << "with every unit, the demand is met";
  EXPECT_TRUE(a.consequence_alarm());
  EXPECT_FALSE(a.case_attainable(kMainPort));
  EXPECT_FALSE(a.case_attainable(kMainStarboard));
  EXPECT_TRUE(a.case_attainable(kBowTunnel1));
  c.thrusters[kBowTunnel1].failure_group = dp::kMaxThrusters + 1U;
  EXPECT_EQ(a.init(c), Status::kInvalidArgument);
}

// The package's own groups (thrusters.json failure_group: port and starboard switchboards, an
// assumed DP class 2 split): a moderate demand survives the loss of either switchboard; after
// one bow tunnel has failed, the loss of the other switchboard would leave no unit at the bow,
// and the consequence analysis says so (a single failure now loses position).
TEST(Allocator, ThePackagesSwitchboardsAreTheWorstCaseFailures) {
  const AllocatorConfig c = paper_config();
  ASSERT_NE(c.thrusters[kBowTunnel1].failure_group, 0U) << "the package names its switchboards";
  ASSERT_NE(c.thrusters[kBowTunnel1].failure_group, c.thrusters[kBowAzimuth].failure_group);
  ThrustAllocator a;
  ASSERT_EQ(a.init(c), Status::kOk);
  const Vector3 tau{1.0e5, 5.0e4, 1.0e6};
  (void)run(a, tau, 80);
  EXPECT_FALSE(a.consequence_alarm()) << "intact: either switchboard's loss holds";
  ASSERT_EQ(a.set_available(kBowTunnel1, false), Status::kOk);
  (void)run(a, tau, 80);
  EXPECT_TRUE(a.consequence_alarm());
  EXPECT_FALSE(a.case_attainable(kBowAzimuth)) << "the starboard switchboard: no bow unit left";
}

}  // namespace

namespace dp::allocation {
namespace {

// An idle azimuth far from where a case needs it (issue 13, found with the package's
// switchboards): the bow azimuth idles pointing aft at its forbidden sector's edge; with the
// starboard main out, the loss of the port switchboard leaves it the only unit for surge. The
// linearised solve from the present angles falls short of a small demand; the consequence
// analysis tries spread start angles before it calls the case unattainable.
//
// Built with the azimuth hold off: with it (issue 12) the azimuth, barely used while it would
// still have to turn, idles where it started instead of turning aft, which is the same case the
// other way round.
TEST(Allocator, AnIdleAzimuthPointingAwayIsNoFalseConsequence) {
  AllocatorConfig c = paper_config();
  c.azimuth_hold_ratio = 0.0;
  ThrustAllocator a;
  ASSERT_EQ(a.init(c), Status::kOk);
  ASSERT_EQ(a.set_available(kMainStarboard, false), Status::kOk);
  (void)run(a, Vector3{-2.0e5, 0.0, 0.0}, 300);  // astern: the azimuth turns aft
  const Vector3 small{5.0e3, -1.2e4, 1.2e5};
  (void)run(a, small, 20);
  std::array<bool, kMaxThrusters> port{};
  for (std::size_t j = 0; j < c.thruster_count; ++j) {
    port[j] = c.thrusters[j].failure_group == c.thrusters[kBowTunnel1].failure_group;
  }
  const double from_present = a.steady_state(small, port).relative_residual;
  std::printf("port switchboard lost, from the present angles: residual %.3g\n", from_present);
  EXPECT_GE(from_present, c.consequence_relative_residual) << "the case this test is about";
  EXPECT_TRUE(a.case_attainable(kBowTunnel1));
  EXPECT_FALSE(a.consequence_alarm());
}

}  // namespace
}  // namespace dp::allocation
