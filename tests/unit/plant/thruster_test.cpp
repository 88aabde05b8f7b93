// Thruster dynamics, faults, and the default layout's attainable forces against Table 3.
#include <gtest/gtest.h>

#include <cmath>

#include "plant_test_support.hpp"
#include "sim_host/plant/thrusters/thruster.hpp"
#include "sim_host/plant/thrusters/thruster_loader.hpp"

namespace dp::plant {
namespace {

ThrusterSpec tunnel() {
  ThrusterSpec s;
  s.id = "t";
  s.type = ThrusterType::kTunnel;
  s.position_m = Vector3(30.0, 0.0, 4.0);
  s.max_forward_thrust_N = 2e5;
  s.max_reverse_thrust_N = 1e5;
  s.time_constant_s = 2.0;
  s.thrust_rate_limit_N_s = 1e9;
  return s;
}

TEST(Thruster, FirstOrderLagReaches63PercentAtTimeConstant) {
  Thruster t(tunnel());
  t.set_demand({1e5, 0.0});
  for (int k = 0; k < 40; ++k) t.advance(0.05, 0.05 * (k + 1));  // 2 s
  EXPECT_NEAR(t.thrust_N(), 1e5 * (1.0 - std::exp(-1.0)), 1.0);
}

TEST(Thruster, RateLimitAndSaturationApply) {
  ThrusterSpec s = tunnel();
  s.thrust_rate_limit_N_s = 2e4;
  Thruster t(s);
  t.set_demand({5e5, 0.0});  // above the 200 kN limit
  double prev = 0.0;
  for (int k = 0; k < 2000; ++k) {
    t.advance(0.05, 0.05 * (k + 1));
    EXPECT_LE(t.thrust_N() - prev, 2e4 * 0.05 + 1e-6);
    prev = t.thrust_N();
  }
  EXPECT_NEAR(t.thrust_N(), 2e5, 1.0);
  t.set_demand({-5e5, 0.0});
  for (int k = 0; k < 2000; ++k) t.advance(0.05, 0.0);
  EXPECT_NEAR(t.thrust_N(), -1e5, 1.0);
}

TEST(Thruster, TunnelForceAndMomentFromPosition) {
  Thruster t(tunnel());
  t.set_demand({1e5, 0.0});
  for (int k = 0; k < 2000; ++k) t.advance(0.05, 0.0);
  const Vector6 f = t.generalised_force();
  EXPECT_NEAR(f[kSway], 1e5, 1.0);
  EXPECT_NEAR(f[kYaw], 30.0 * 1e5, 30.0);
  EXPECT_NEAR(f[kRoll], -4.0 * 1e5, 4.0);  // K = -z Y (tunnel below the CO)
  EXPECT_NEAR(f[kSurge], 0.0, 1e-6);
}

TEST(Thruster, AzimuthSlewsAtItsRate) {
  ThrusterSpec s = tunnel();
  s.type = ThrusterType::kAzimuth;
  s.azimuth_slew_rate_rad_s = 10.0 * kRadPerDeg;
  Thruster t(s);
  t.set_demand({1e5, 90.0 * kRadPerDeg});
  for (int k = 0; k < 20; ++k) t.advance(0.05, 0.0);  // 1 s
  EXPECT_NEAR(t.azimuth_rad(), 10.0 * kRadPerDeg, 1e-9);
  for (int k = 0; k < 400; ++k) t.advance(0.05, 0.0);
  EXPECT_NEAR(t.azimuth_rad(), 90.0 * kRadPerDeg, 1e-9);
  // Shortest way round: from 90 to -170 deg turns through 180, not back through 0.
  t.set_demand({1e5, -170.0 * kRadPerDeg});
  t.advance(1.0, 0.0);
  EXPECT_NEAR(t.azimuth_rad(), 100.0 * kRadPerDeg, 1e-9);
}

TEST(Thruster, FaultsTripStuckAndFeedbackLoss) {
  Thruster t(tunnel());
  t.set_demand({1e5, 0.0});
  for (int k = 0; k < 400; ++k) t.advance(0.05, 0.05 * k);
  const double running = t.thrust_N();
  t.set_fault(ThrusterFault::kStuck);
  t.set_demand({-1e5, 0.0});
  for (int k = 0; k < 100; ++k) t.advance(0.05, 0.0);
  EXPECT_EQ(t.thrust_N(), running);
  t.set_fault(ThrusterFault::kFeedbackLoss);
  for (int k = 0; k < 400; ++k) t.advance(0.05, 0.0);
  EXPECT_FALSE(t.feedback().valid);
  EXPECT_EQ(t.feedback().thrust_N, running);  // frozen at the loss
  EXPECT_LT(t.thrust_N(), 0.0);               // the actuator still follows the demand
  t.set_fault(ThrusterFault::kTrip);
  for (int k = 0; k < 1000; ++k) t.advance(0.05, 0.0);
  EXPECT_NEAR(t.thrust_N(), 0.0, 1.0);
  EXPECT_TRUE(t.feedback().tripped);
  EXPECT_TRUE(t.feedback().valid);
}

// The faults its drive does not know about: each keeps Ready and no Fault, and each gives way
// to the stop request (a fresh Enable = 0).
TEST(Thruster, SilentFaultsStuckAtRatioDriveOffAzimuthStuckFeedbackFrozen) {
  auto run = [](Thruster& t, double seconds, double& time_s) {
    for (int k = 0; k < static_cast<int>(seconds / 0.05); ++k) t.advance(0.05, time_s += 0.05);
  };
  double time_s = 0.0;
  {
    Thruster t(tunnel());
    t.set_demand({5e4, 0.0});
    run(t, 20.0, time_s);
    t.set_fault(ThrusterFault::kStuck, 1.6e5);  // runs to 160 kN and stays
    t.set_demand({-5e4, 0.0});
    run(t, 30.0, time_s);
    EXPECT_NEAR(t.thrust_N(), 1.6e5, 1.0);
    EXPECT_FALSE(t.feedback().tripped);
    EXPECT_NEAR(t.feedback().thrust_N, 1.6e5, 1.0);  // the feedback tells the truth
    t.set_demand({0.0, 0.0, true});                  // stop request
    run(t, 30.0, time_s);
    EXPECT_NEAR(t.thrust_N(), 0.0, 1.0);
  }
  {
    Thruster t(tunnel());
    t.set_demand({5e4, 0.0});
    run(t, 20.0, time_s);
    t.set_fault(ThrusterFault::kDriveOff);  // against +50 kN: full reverse
    run(t, 30.0, time_s);
    EXPECT_NEAR(t.thrust_N(), -1e5, 1.0);
    EXPECT_FALSE(t.feedback().tripped);
    t.set_demand({0.0, 0.0, true});
    run(t, 30.0, time_s);
    EXPECT_NEAR(t.thrust_N(), 0.0, 1.0);
  }
  {
    ThrusterSpec s = tunnel();
    s.type = ThrusterType::kAzimuth;
    s.azimuth_slew_rate_rad_s = 0.2;
    s.max_reverse_thrust_N = 0.0;
    Thruster t(s);
    t.set_fault(ThrusterFault::kAzimuthStuck);
    t.set_demand({1e5, 1.0});
    run(t, 30.0, time_s);
    EXPECT_EQ(t.azimuth_rad(), 0.0);        // stays
    EXPECT_NEAR(t.thrust_N(), 1e5, 10.0);   // thrust follows
    t.set_fault(ThrusterFault::kDriveOff);  // an azimuth cannot reverse: full ahead
    run(t, 30.0, time_s);
    EXPECT_NEAR(t.thrust_N(), 2e5, 10.0);
  }
  {
    Thruster t(tunnel());
    t.set_demand({5e4, 0.0});
    run(t, 20.0, time_s);
    const double at_fault = t.feedback().thrust_N;
    t.set_fault(ThrusterFault::kFeedbackFrozen);
    t.set_demand({-5e4, 0.0});
    run(t, 30.0, time_s);
    EXPECT_NEAR(t.thrust_N(), -5e4, 10.0);  // the unit follows
    EXPECT_TRUE(t.feedback().valid);
    EXPECT_EQ(t.feedback().thrust_N, at_fault);      // the feedback does not
    EXPECT_NEAR(t.feedback().time_s, time_s, 1e-9);  // but comes on time
    t.set_fault(ThrusterFault::kNone);
    run(t, 0.1, time_s);
    EXPECT_NEAR(t.feedback().thrust_N, -5e4, 10.0);
  }
}

// Every corner of the Table 3 box is attainable by the default layout: projected gradient on
// min |B u - tau|^2 over the thrusters' box (tunnels, propellers) and disc (azimuth) limits,
// a convex problem, so a zero residual proves feasibility.
TEST(ThrusterLayout, DefaultLayoutCoversTable3Corners) {
  const auto r = load_thrusters(test::kThrusterFile);
  ASSERT_TRUE(r.ok()) << r.error().message();
  struct Var {
    Eigen::Vector3d col;  // effect on [X Y N] per N
    double lo, hi;
    int disc_partner;  // index of the other azimuth component, or -1
  };
  std::vector<Var> vars;
  for (const auto& s : r.value()) {
    const double x = s.position_m[0], y = s.position_m[1];
    if (s.type == ThrusterType::kTunnel) {
      vars.push_back({{0.0, 1.0, x}, -s.max_reverse_thrust_N, s.max_forward_thrust_N, -1});
    } else if (s.type == ThrusterType::kMainPropeller) {
      vars.push_back({{1.0, 0.0, -y}, -s.max_reverse_thrust_N, s.max_forward_thrust_N, -1});
    } else {
      const int k = static_cast<int>(vars.size());
      vars.push_back({{1.0, 0.0, -y}, -s.max_forward_thrust_N, s.max_forward_thrust_N, k + 1});
      vars.push_back({{0.0, 1.0, x}, -s.max_forward_thrust_N, s.max_forward_thrust_N, k});
    }
  }
  const Eigen::Vector3d weight(1.0, 1.0, 1.0 / 30.0);  // moments in N m over a 30 m lever
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d tau((corner & 1) ? 1.0e6 : -1.0e6, (corner & 2) ? 3.0e5 : -3.0e5,
                              (corner & 4) ? 7.62e6 : -7.62e6);
    Eigen::VectorXd u = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(vars.size()));
    Eigen::Vector3d res = -tau;
    for (int it = 0; it < 20000; ++it) {
      res = -tau;
      for (std::size_t k = 0; k < vars.size(); ++k)
        res += vars[k].col * u[static_cast<Eigen::Index>(k)];
      for (std::size_t k = 0; k < vars.size(); ++k) {
        const double g = vars[k].col.cwiseProduct(weight).cwiseProduct(weight).dot(res);
        u[static_cast<Eigen::Index>(k)] -= 0.3 * g;
      }
      for (std::size_t k = 0; k < vars.size(); ++k) {
        auto& uk = u[static_cast<Eigen::Index>(k)];
        if (vars[k].disc_partner < 0) {
          uk = std::clamp(uk, vars[k].lo, vars[k].hi);
        } else if (vars[k].disc_partner > static_cast<int>(k)) {
          auto& um = u[vars[k].disc_partner];
          const double mag = std::hypot(uk, um);
          if (mag > vars[k].hi) {
            uk *= vars[k].hi / mag;
            um *= vars[k].hi / mag;
          }
        }
      }
    }
    EXPECT_LT(res.cwiseProduct(weight).norm(), 100.0)
        << "corner " << tau.transpose() << " residual " << res.transpose();
  }
}

}  // namespace
}  // namespace dp::plant
