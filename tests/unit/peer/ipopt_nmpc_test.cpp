// The IPOPT multiple-shooting NMPC peer (sim_host/peer): derivatives, agreement with the
// firmware's analytic law on the paper's cost, the thrust box, closed loop on the Table 2 model,
// solver failure and parameter validation.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>

#include "firmware/control/nmpc_controller.hpp"
#include "sim_host/peer/ipopt_nmpc.hpp"
#include "sim_host/peer/jet2.hpp"
#include "sim_host/peer/shooting_model.hpp"
#include "sim_host/tools/model3dof_sim.hpp"
#include "tests/unit/control/table2_vessel.hpp"

namespace {

using dp::Status;
using dp::Vector3;
using dp::control::ControllerInput;
using dp::control::ControllerOutput;
namespace test = dp::control::test;
namespace peer = dp::peer;

peer::ShootingModel table2_shooting_model() {
  const auto model = test::table2_model();
  peer::ShootingModel m;
  m.drift = model.drift();
  m.mass_inv = model.mass_inv();
  m.state_scale = {1.0, 1.0, 0.01, 0.1, 0.1, 0.001};
  m.input_scale = test::table3_limits().max_abs;
  m.eta_target = Vector3{3.0, -2.0, 0.4};
  m.q_output = Vector3{1.0, 2.0, 300.0};
  m.r_input = Vector3{1e-12, 2e-11, 3e-14};
  m.interval_s = 1.5;
  m.substeps = 2;
  return m;
}

// Jet2 first and second derivatives of one RK4 interval against central differences.
TEST(IpoptPeerJet, ShootingStepDerivativesMatchFiniteDifferences) {
  const peer::ShootingModel m = table2_shooting_model();
  const std::array<double, 9> w0{1.0, -2.0, 30.0, 3.0, -1.5, 4.0, 0.3, -0.6, 0.2};
  using J = peer::Jet2<9>;
  std::array<J, 6> z;
  std::array<J, 3> v;
  for (std::size_t i = 0; i < 6; ++i) {
    z[i] = J::variable(w0[i], i);
  }
  for (std::size_t i = 0; i < 3; ++i) {
    v[i] = J::variable(w0[6 + i], 6 + i);
  }
  std::array<J, 6> zn;
  J q;
  m.step(z, v, zn, q);
  // f(w) as 7 outputs (6 states + cost).
  auto eval = [&](const std::array<double, 9>& w) {
    std::array<double, 6> zz{};
    std::array<double, 3> vv{};
    std::copy(w.begin(), w.begin() + 6, zz.begin());
    std::copy(w.begin() + 6, w.end(), vv.begin());
    std::array<double, 6> out{};
    double c = 0.0;
    m.step(zz, vv, out, c);
    std::array<double, 7> r{};
    std::copy(out.begin(), out.end(), r.begin());
    r[6] = c;
    return r;
  };
  const auto f0 = eval(w0);
  const double hstep = 1e-4;
  for (std::size_t o = 0; o < 7; ++o) {
    const J& y = o < 6 ? zn[o] : q;
    EXPECT_NEAR(y.v, f0[o], 1e-12 * (1.0 + std::abs(f0[o])));
    for (std::size_t a = 0; a < 9; ++a) {
      auto wp = w0;
      auto wm = w0;
      wp[a] += hstep;
      wm[a] -= hstep;
      const double fd = (eval(wp)[o] - eval(wm)[o]) / (2.0 * hstep);
      EXPECT_NEAR(y.g[a], fd, 1e-6 * (1.0 + std::abs(fd))) << "output " << o << " var " << a;
      for (std::size_t b = 0; b < 9; ++b) {
        auto wpp = w0;
        auto wpm = w0;
        auto wmp = w0;
        auto wmm = w0;
        wpp[a] += hstep;
        wpp[b] += hstep;
        wpm[a] += hstep;
        wpm[b] -= hstep;
        wmp[a] -= hstep;
        wmp[b] += hstep;
        wmm[a] -= hstep;
        wmm[b] -= hstep;
        const double fd2 =
            (eval(wpp)[o] - eval(wpm)[o] - eval(wmp)[o] + eval(wmm)[o]) / (4.0 * hstep * hstep);
        EXPECT_NEAR(y.hess(a, b), fd2, 1e-4 * (1.0 + std::abs(fd2)))
            << "output " << o << " vars " << a << "," << b;
      }
    }
  }
}

// Near the target; errors scaled with (T / 9 s)^2 and velocities with T / 9 s so the law's
// demand (~ M e / T^2) stays inside the box for every horizon.
ControllerInput near_target_input(int i, double horizon_s) {
  ControllerInput in;
  const double k = static_cast<double>(i);
  const double a = horizon_s / 9.0;
  in.eta = a * a *
           Vector3{0.3 * std::sin(k), -0.2 * std::cos(1.3 * k), test::deg(0.3) * std::sin(0.7 * k)};
  in.nu = a * Vector3{0.01 * std::cos(k), -0.008 * std::sin(2.0 * k), 1e-4 * std::cos(0.5 * k)};
  in.eta_d = Vector3{0.0, 0.0, 0.0};
  return in;
}

// Unsaturated, short horizon: the exact optimum of eq. (20) (IPOPT, RK4 prediction) and the
// firmware's Taylor-approximated law (eq. 48) agree.
void expect_agreement(double horizon_s, double rel_tol) {
  dp::control::NmpcController<3> fw;
  const auto params = test::paper_params(horizon_s);
  ASSERT_EQ(fw.configure(test::table2_model(), params, test::table3_limits()), Status::kOk);
  auto ip = peer::make_ipopt_controller(peer::IpoptNmpcKind::kPaperCost, test::table2_model(),
                                        params, test::table3_limits());
  double worst = 0.0;
  for (int i = 0; i < 8; ++i) {
    const ControllerInput in = near_target_input(i, horizon_s);
    ControllerOutput a;
    ControllerOutput b;
    ASSERT_EQ(fw.step(in, 0.1, a), Status::kOk);
    ASSERT_EQ(ip->step(in, 0.1, b), Status::kOk) << ip->last_stats().status_name;
    ASSERT_FALSE(a.saturated);
    ASSERT_FALSE(b.saturated);
    for (int j = 0; j < 3; ++j) {
      const double lim = test::table3_limits().max_abs(j);
      const double rel = std::abs(a.u_law(j) - b.u_law(j)) / lim;
      worst = std::max(worst, rel);
      EXPECT_LT(rel, rel_tol) << "T " << horizon_s << " axis " << j << " fw " << a.u_law(j)
                              << " ipopt " << b.u_law(j);
    }
    EXPECT_EQ(b.tau, b.u_law);  // no feed-forward here
  }
  std::printf("T = %.1f s: max |u_ipopt - u_fw| / limit = %.3g\n", horizon_s, worst);
}

// Measured (max over 8 states, fraction of the axis limit): T = 1.5 s 1.5e-4... see the printout;
// the gap shrinks roughly like T^2 (Taylor truncation after y^(3)).
TEST(IpoptPeerPaperCost, AgreesWithAnalyticLawShortHorizon) {
  expect_agreement(1.5, 5e-4);
  expect_agreement(3.0, 2e-3);
}

TEST(IpoptPeerPaperCost, AgreesWithAnalyticLawPaperHorizon) {
  expect_agreement(9.0, 3e-2);
}

TEST(IpoptPeerPaperCost, SaturatedRespectsBox) {
  auto ip = peer::make_ipopt_controller(peer::IpoptNmpcKind::kPaperCost, test::table2_model(),
                                        test::paper_params(9.0), test::table3_limits());
  const Vector3 lim = test::table3_limits().max_abs;
  ControllerInput in;
  in.eta_d = Vector3{100.0, 100.0, test::deg(30.0)};
  in.mu_hat = Vector3{2e4, -1e4, 1e5};
  in.tau_env_hat = Vector3{-5e4, 3e4, -2e5};
  ControllerOutput out;
  ASSERT_EQ(ip->step(in, 0.1, out), Status::kOk) << ip->last_stats().status_name;
  EXPECT_TRUE(out.saturated);
  const Vector3 ff = in.mu_hat - in.tau_env_hat;
  for (int j = 0; j < 3; ++j) {
    EXPECT_LE(std::abs(out.tau(j)), lim(j) * (1.0 + 1e-12));
    EXPECT_NEAR(out.tau(j), out.u_law(j) + ff(j), 1e-6 * lim(j));
  }
  // Far from the target the surge and sway demands sit on the box.
  EXPECT_NEAR(out.tau(0), lim(0), 1e-6 * lim(0));
  EXPECT_NEAR(out.tau(1), lim(1), 1e-6 * lim(1));
}

// Saturated, short horizon: the exact box-constrained optimum of eq. (20) and the firmware's
// constrained mode (exact box QP on the Taylor-approximated cost) have the same active set, with
// feed-forward; the free axes then differ by up to ~3 % of their limit (measured 0.032 at
// T = 3 s: with surge or sway held on the box the free axes amplify the Taylor error).
TEST(IpoptPeerPaperCost, SaturatedAgreesWithFirmwareConstrainedMode) {
  const auto params = test::paper_params(3.0, dp::control::NmpcMode::kConstrained);
  dp::control::NmpcController<3> fw;
  ASSERT_EQ(fw.configure(test::table2_model(), params, test::table3_limits()), Status::kOk);
  auto ip = peer::make_ipopt_controller(peer::IpoptNmpcKind::kPaperCost, test::table2_model(),
                                        params, test::table3_limits());
  const Vector3 lim = test::table3_limits().max_abs;
  double worst = 0.0;
  int saturated = 0;
  for (int i = 0; i < 6; ++i) {
    ControllerInput in = near_target_input(i, 3.0);
    in.eta *= 15.0;  // several times the demand: some axes on the box
    in.mu_hat = Vector3{1e4, -5e3, 2e4} * static_cast<double>(i % 3);
    in.tau_env_hat = Vector3{-2e4, 1e4, -5e4} * static_cast<double>(i % 2);
    ControllerOutput a;
    ControllerOutput b;
    ASSERT_EQ(fw.step(in, 0.1, a), Status::kOk);
    ASSERT_EQ(ip->step(in, 0.1, b), Status::kOk) << ip->last_stats().status_name;
    EXPECT_EQ(a.saturated, b.saturated) << "state " << i;
    saturated += b.saturated ? 1 : 0;
    for (int j = 0; j < 3; ++j) {
      EXPECT_LE(std::abs(b.tau(j)), lim(j) * (1.0 + 1e-12));
      const double rel = std::abs(a.tau(j) - b.tau(j)) / lim(j);
      worst = std::max(worst, rel);
      // Same active set (axis on the box or not).
      const bool fw_on = std::abs(a.tau(j)) >= lim(j) * (1.0 - 1e-6);
      const bool ip_on = std::abs(b.tau(j)) >= lim(j) * (1.0 - 1e-6);
      EXPECT_EQ(fw_on, ip_on) << "state " << i << " axis " << j;
      EXPECT_LT(rel, 5e-2) << "state " << i << " axis " << j << " fw " << a.tau(j) << " ipopt "
                           << b.tau(j);
    }
  }
  EXPECT_GE(saturated, 3);
  std::printf(
      "saturated, T = 3 s: %d of 6 states on the box; max |tau_ipopt - tau_fw| / limit = "
      "%.3g\n",
      saturated, worst);
}

// Heading across +-pi: the error is wrapped like the firmware's (turn 2 deg, not 358 deg), and
// the feed-forward of eq. (49) shifts tau, not the optimal model input u.
TEST(IpoptPeerPaperCost, WrapsHeadingAndAddsFeedForward) {
  const auto params = test::paper_params(3.0);
  dp::control::NmpcController<3> fw;
  ASSERT_EQ(fw.configure(test::table2_model(), params, test::table3_limits()), Status::kOk);
  auto ip = peer::make_ipopt_controller(peer::IpoptNmpcKind::kPaperCost, test::table2_model(),
                                        params, test::table3_limits());
  ControllerInput in = near_target_input(3, 3.0);
  in.eta.z() = test::deg(179.99);
  in.eta_d = Vector3{in.eta.x() + 0.01, in.eta.y() - 0.01, test::deg(-179.99)};
  ControllerOutput a;
  ControllerOutput b;
  ASSERT_EQ(fw.step(in, 0.1, a), Status::kOk);
  ASSERT_EQ(ip->step(in, 0.1, b), Status::kOk) << ip->last_stats().status_name;
  const Vector3 lim = test::table3_limits().max_abs;
  for (int j = 0; j < 3; ++j) {
    EXPECT_LT(std::abs(a.u_law(j) - b.u_law(j)) / lim(j), 2e-3) << "axis " << j;
  }
  EXPECT_GT(b.u_law(2), 0.0);  // turns clockwise through 180 deg
  ControllerInput with_ff = in;
  with_ff.mu_hat = Vector3{3e4, -2e4, 1e5};
  with_ff.tau_env_hat = Vector3{-1e4, 1e4, -3e5};
  ControllerOutput c;
  ASSERT_EQ(ip->step(with_ff, 0.1, c), Status::kOk) << ip->last_stats().status_name;
  const Vector3 ff = with_ff.mu_hat - with_ff.tau_env_hat;
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(c.u_law(j), b.u_law(j), 1e-6 * lim(j));
    EXPECT_NEAR(c.tau(j), b.u_law(j) + ff(j), 1e-6 * lim(j));
  }
  EXPECT_FALSE(c.saturated);
}

TEST(IpoptPeerLongHorizon, DrivesTable2ModelToTarget) {
  auto ip = peer::make_ipopt_controller(peer::IpoptNmpcKind::kLongHorizon, test::table2_model(),
                                        test::paper_params(9.0), test::table3_limits());
  const dp::sim::Model3DofSim plant(test::table2_mass(), test::table2_damping());
  dp::sim::MoveScenario sc;
  sc.eta_d = Vector3{100.0, 100.0, test::deg(30.0)};
  sc.control_period_s = 1.0;
  sc.rk4_substeps = 10;
  sc.duration_s = 110.0;
  sc.hold_from_s = 100.0;
  const Vector3 lim = test::table3_limits().max_abs;
  Vector3 peak = Vector3::Zero();
  const auto t0 = std::chrono::steady_clock::now();
  const auto m = dp::sim::run_move(*ip, plant, sc, lim);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto s = ip->summary();
  std::printf(
      "long horizon: final error %.3g m %.3g m %.3g deg; settle %.1f/%.1f/%.1f s; overshoot "
      "%.2f m %.2f m %.2f deg; steps %zu median %.2f ms p99 %.2f ms mean it %.1f; wall %.1f s\n",
      m.final_error(0), m.final_error(1), m.final_error(2) * dp::kDegPerRad, m.settling_time_s(0),
      m.settling_time_s(1), m.settling_time_s(2), m.overshoot(0), m.overshoot(1),
      m.overshoot(2) * dp::kDegPerRad, s.steps, 1e3 * s.median_solve_s, 1e3 * s.p99_solve_s,
      s.mean_iterations, wall);
  peak = m.peak_abs_tau;
  EXPECT_EQ(m.failed_steps, 0);
  EXPECT_LT(std::abs(m.final_error(0)), 0.5);
  EXPECT_LT(std::abs(m.final_error(1)), 0.5);
  EXPECT_LT(std::abs(m.final_error(2)), test::deg(0.5));
  EXPECT_LT(m.max_error_after_hold(0), 0.5);  // and stays there over the last 10 s
  EXPECT_LT(m.max_error_after_hold(1), 0.5);
  EXPECT_LT(m.max_error_after_hold(2), test::deg(0.5));
  for (int j = 0; j < 3; ++j) {
    EXPECT_LE(peak(j), lim(j) * (1.0 + 1e-12));
  }
}

// The SIL situation in small (issue 12): the oracle's feed-forward mu_hat - tau_env_hat carries
// a wave-frequency part several times the thrust limit, and a constant force is missing from it
// (the oracle's linear current force against the plant's quadratic drag). The long-horizon peer
// (feed-forward low-pass, disturbance observer, common-cost weights) must settle and beat the
// paper law on the common cost J = int [e_N^2 + e_E^2 + (57.3 e_psi)^2 + 100 sum (tau/lim)^2] dt.
double rad2deg(double r) {
  return r * dp::kDegPerRad;
}

struct DisturbedMove {
  double cost_m2s{0.0};
  Vector3 final_error{Vector3::Zero()};     // [m, m, rad]
  Vector3 max_error_late{Vector3::Zero()};  // max |e| over the last 30 s
  int failed_steps{0};
};

template <typename Ctl>
DisturbedMove run_disturbed_move(Ctl& ctl) {
  const dp::sim::Model3DofSim plant(test::table2_mass(), test::table2_damping());
  const Vector3 lim = test::table3_limits().max_abs;
  const Vector3 target{100.0, 100.0, test::deg(30.0)};
  // Missing from the estimate: constant in NED (30 kN north, -20 kN east) and 300 kN m yaw.
  const Vector3 missing_ned{3e4, -2e4, 3e5};
  constexpr double kPeriodS = 0.5;
  constexpr double kDurationS = 200.0;
  constexpr double kWavePeriodS = 8.5;  // condition 1 peak period
  constexpr double kMPerRad = dp::kDegPerRad;
  dp::sim::State6 s = dp::sim::State6::Zero();
  DisturbedMove m;
  const int n = static_cast<int>(std::lround(kDurationS / kPeriodS));
  for (int k = 0; k <= n; ++k) {
    const double t = k * kPeriodS;
    const double c = std::cos(s(2));
    const double sn = std::sin(s(2));
    // Known, zero-mean, 4x the sway limit (as the SIL oracle's sway feed-forward, README).
    const double w = std::sin(2.0 * std::numbers::pi * t / kWavePeriodS);
    const Vector3 wave_body{2e5 * w, 1.2e6 * w, 4e6 * w};
    ControllerInput in;
    in.eta = s.head<3>();
    in.nu = s.tail<3>();
    in.eta_d = target;
    in.tau_env_hat = wave_body;
    ControllerOutput out;
    if (ctl.step(in, kPeriodS, out) != Status::kOk) {
      ++m.failed_steps;
    }
    Vector3 e = s.head<3>() - target;
    e.z() = std::remainder(e.z(), 2.0 * std::numbers::pi);
    const double l = e.x() * e.x() + e.y() * e.y() + kMPerRad * kMPerRad * e.z() * e.z() +
                     100.0 * out.tau.cwiseQuotient(lim).squaredNorm();
    m.cost_m2s += (k == 0 || k == n ? 0.5 : 1.0) * l * kPeriodS;
    if (t >= kDurationS - 30.0) {
      m.max_error_late = m.max_error_late.cwiseMax(e.cwiseAbs());
    }
    m.final_error = e;
    if (k == n) {
      break;
    }
    const Vector3 missing_body{c * missing_ned.x() + sn * missing_ned.y(),
                               -sn * missing_ned.x() + c * missing_ned.y(), missing_ned.z()};
    const Vector3 force = out.tau + wave_body + missing_body;
    for (int j = 0; j < 5; ++j) {
      plant.rk4(s, force, kPeriodS / 5.0);
    }
  }
  return m;
}

TEST(IpoptPeerLongHorizon, SettlesUnderWaveFeedForwardAndMissingForceBelowPaperLawCost) {
  auto ip = peer::make_ipopt_controller(peer::IpoptNmpcKind::kLongHorizon, test::table2_model(),
                                        test::paper_params(9.0), test::table3_limits());
  const auto t0 = std::chrono::steady_clock::now();
  const DisturbedMove lh = run_disturbed_move(*ip);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  dp::control::NmpcController<3> fw;
  ASSERT_EQ(fw.configure(test::table2_model(), test::paper_params(9.0), test::table3_limits()),
            Status::kOk);
  const DisturbedMove paper = run_disturbed_move(fw);
  const Vector3 d = ip->disturbance_estimate();
  std::printf(
      "disturbed move: long horizon J %.4g m^2 s, final %.3g m %.3g m %.3g deg, late max %.3g m "
      "%.3g m %.3g deg, d_hat %.3g N %.3g N %.3g N m, wall %.1f s; paper law J %.4g m^2 s, "
      "final %.3g m %.3g m %.3g deg\n",
      lh.cost_m2s, lh.final_error(0), lh.final_error(1), rad2deg(lh.final_error(2)),
      lh.max_error_late(0), lh.max_error_late(1), rad2deg(lh.max_error_late(2)), d(0), d(1), d(2),
      wall, paper.cost_m2s, paper.final_error(0), paper.final_error(1),
      rad2deg(paper.final_error(2)));
  EXPECT_EQ(lh.failed_steps, 0);
  // Settled: within the 2 % band (2 m, 0.6 deg) over the last 30 s, offset-free at the end.
  EXPECT_LT(lh.max_error_late(0), 2.0);
  EXPECT_LT(lh.max_error_late(1), 2.0);
  EXPECT_LT(lh.max_error_late(2), test::deg(0.6));
  EXPECT_LT(std::abs(lh.final_error(0)), 0.5);
  EXPECT_LT(std::abs(lh.final_error(1)), 0.5);
  EXPECT_LT(std::abs(lh.final_error(2)), test::deg(0.2));
  EXPECT_LT(lh.cost_m2s, paper.cost_m2s);
}

// Thrust rate limit: the first block within rate * dt of the last command, consecutive blocks
// within rate * h.
TEST(IpoptPeerLongHorizon, ThrustRateLimitHolds) {
  auto p = peer::long_horizon_params(test::table3_limits());
  p.thrust_rate_limit = Vector3{2e5, 8e4, 2.4e6};
  auto ip = peer::make_ipopt_controller(test::table2_model(), p, test::table3_limits());
  ControllerInput in;
  in.eta_d = Vector3{100.0, 100.0, test::deg(30.0)};
  const double dt = 0.5;
  const double h = p.horizon_s / p.intervals;
  Vector3 last = Vector3::Zero();
  for (int k = 0; k < 3; ++k) {
    ControllerOutput out;
    ASSERT_EQ(ip->step(in, dt, out), Status::kOk) << ip->last_stats().status_name;
    for (int j = 0; j < 3; ++j) {
      EXPECT_LE(std::abs(out.tau(j) - last(j)), p.thrust_rate_limit(j) * dt * (1.0 + 1e-6));
    }
    const auto& plan = ip->input_plan();
    for (std::size_t b = 1; b < plan.size(); ++b) {
      for (int j = 0; j < 3; ++j) {
        EXPECT_LE(std::abs(plan[b](j) - plan[b - 1](j)), p.thrust_rate_limit(j) * h * (1.0 + 1e-6));
      }
    }
    last = out.tau;
  }
  EXPECT_GT(last(0), 0.0);  // moving off towards the target
}

TEST(IpoptPeerFailure, IterationLimitGivesNonOkAndZeroTau) {
  auto p = peer::paper_cost_params(test::paper_params(9.0));
  p.max_iterations = 1;
  auto ip = peer::make_ipopt_controller(test::table2_model(), p, test::table3_limits());
  ControllerInput in;
  in.eta_d = Vector3{100.0, 100.0, test::deg(30.0)};
  ControllerOutput out;
  out.tau = Vector3::Ones();
  EXPECT_NE(ip->step(in, 0.1, out), Status::kOk);
  EXPECT_EQ(out.tau, Vector3::Zero());
  EXPECT_EQ(out.u_law, Vector3::Zero());
  EXPECT_FALSE(ip->last_stats().ok);
  EXPECT_EQ(ip->summary().failures, 1U);
  in.eta.x() = std::nan("");
  EXPECT_EQ(ip->step(in, 0.1, out), Status::kNotFinite);
  EXPECT_EQ(out.tau, Vector3::Zero());
}

// IPOPT 3.11 keeps counting CPU time across ReOptimizeTNLP calls; the limit must stay per step.
TEST(IpoptPeerFailure, CpuTimeLimitIsPerStep) {
  auto p = peer::paper_cost_params(test::paper_params(9.0));
  p.max_cpu_time_s = 0.3;
  auto ip = peer::make_ipopt_controller(test::table2_model(), p, test::table3_limits());
  ControllerInput in;
  in.eta_d = Vector3{100.0, 100.0, test::deg(30.0)};
  ControllerOutput out;
  const std::clock_t c0 = std::clock();
  int steps = 0;
  // Until the process has used twice the per-step limit.
  while (static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC < 2.0 * p.max_cpu_time_s) {
    in.eta.x() = 0.01 * steps;  // a slightly different problem each step
    ASSERT_EQ(ip->step(in, 0.1, out), Status::kOk)
        << "step " << steps << ": " << ip->last_stats().status_name;
    ++steps;
  }
  EXPECT_GT(steps, 3);
}

TEST(IpoptPeerParams, InvalidParametersAreRefused) {
  const auto model = test::table2_model();
  const auto lim = test::table3_limits();
  auto bad = [&](auto edit) {
    auto p = peer::long_horizon_params(lim);
    edit(p);
    EXPECT_THROW((void)peer::make_ipopt_controller(model, p, lim), std::invalid_argument);
  };
  bad([](peer::IpoptNmpcParams& p) { p.horizon_s = 0.0; });
  bad([](peer::IpoptNmpcParams& p) { p.horizon_s = std::nan(""); });
  bad([](peer::IpoptNmpcParams& p) { p.intervals = 0; });
  bad([](peer::IpoptNmpcParams& p) { p.input_blocks = 7; });
  bad([](peer::IpoptNmpcParams& p) { p.rk4_substeps = 0; });
  bad([](peer::IpoptNmpcParams& p) { p.q_output.x() = -1.0; });
  bad([](peer::IpoptNmpcParams& p) {
    p.q_output.setZero();
    p.p_terminal.setZero();
  });
  bad([](peer::IpoptNmpcParams& p) { p.max_iterations = 0; });
  bad([](peer::IpoptNmpcParams& p) { p.tolerance = -1.0; });
  auto paper = test::paper_params(9.0);
  paper.lambda2 = 0.0;
  EXPECT_THROW((void)peer::paper_cost_params(paper), std::invalid_argument);
  dp::control::ThrustLimits zero;
  EXPECT_THROW((void)peer::make_ipopt_controller(peer::IpoptNmpcKind::kPaperCost, model,
                                                 test::paper_params(9.0), zero),
               std::invalid_argument);
  const dp::control::ControlModel uninitialised;
  EXPECT_THROW((void)peer::make_ipopt_controller(peer::IpoptNmpcKind::kPaperCost, uninitialised,
                                                 test::paper_params(9.0), lim),
               std::invalid_argument);
  EXPECT_THROW((void)peer::parse_ipopt_kind("ipopt_fast"), std::invalid_argument);
  EXPECT_EQ(peer::parse_ipopt_kind("ipopt_paper_cost"), peer::IpoptNmpcKind::kPaperCost);
  EXPECT_EQ(peer::parse_ipopt_kind("ipopt_long_horizon"), peer::IpoptNmpcKind::kLongHorizon);
}

}  // namespace

namespace {

// Settings study (not part of the suite: --gtest_also_run_disabled_tests): iterations and solve
// time of the long-horizon controller for a few solver settings.
TEST(IpoptPeerStudy, DISABLED_LongHorizonSolverSettings) {
  const Vector3 lim = test::table3_limits().max_abs;
  const dp::sim::Model3DofSim plant(test::table2_mass(), test::table2_damping());
  for (int variant = 0; variant < 4; ++variant) {
    auto p = peer::long_horizon_params(test::table3_limits());
    p.rk4_substeps = (variant & 1) != 0 ? 1 : 2;
    p.warm_start_multipliers = (variant & 2) != 0;
    auto ip = peer::make_ipopt_controller(test::table2_model(), p, test::table3_limits());
    dp::sim::MoveScenario sc;
    sc.eta_d = Vector3{100.0, 100.0, test::deg(30.0)};
    sc.control_period_s = 1.0;
    sc.rk4_substeps = 10;
    sc.duration_s = 150.0;
    const auto c0 = std::clock();
    const auto m = dp::sim::run_move(*ip, plant, sc, lim);
    const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    const auto s = ip->summary();
    std::printf(
        "substeps %d warm_mult %d: err %.2g m %.2g m %.2g deg settle %.0f/%.0f/%.0f s overshoot "
        "%.2f m %.2f m %.2f deg; median %.2f ms p99 %.2f ms it %.2f fail %zu cpu/step %.2f ms\n",
        p.rk4_substeps, p.warm_start_multipliers ? 1 : 0, m.final_error(0), m.final_error(1),
        m.final_error(2) * dp::kDegPerRad, m.settling_time_s(0), m.settling_time_s(1),
        m.settling_time_s(2), m.overshoot(0), m.overshoot(1), m.overshoot(2) * dp::kDegPerRad,
        1e3 * s.median_solve_s, 1e3 * s.p99_solve_s, s.mean_iterations, s.failures,
        1e3 * cpu / static_cast<double>(s.steps));
  }
}

}  // namespace

namespace {

// Closed-loop study (not part of the suite): the paper-cost IPOPT controller against the
// firmware's clipped law and constrained mode on the paper's move at T = 9 s, 0.1 s period.
TEST(IpoptPeerStudy, DISABLED_PaperCostClosedLoop) {
  const Vector3 lim = test::table3_limits().max_abs;
  const dp::sim::Model3DofSim plant(test::table2_mass(), test::table2_damping());
  dp::sim::MoveScenario sc;
  sc.eta_d = Vector3{100.0, 100.0, test::deg(30.0)};
  sc.control_period_s = 0.1;
  sc.duration_s = 250.0;
  auto print = [](const char* name, const dp::sim::MoveMetrics& m) {
    std::printf(
        "%-22s settle %.1f/%.1f/%.1f s overshoot %.2f m %.2f m %.2f deg final %.2g m "
        "%.2g m %.2g deg max rate %.3g /s\n",
        name, m.settling_time_s(0), m.settling_time_s(1), m.settling_time_s(2), m.overshoot(0),
        m.overshoot(1), m.overshoot(2) * dp::kDegPerRad, m.final_error(0), m.final_error(1),
        m.final_error(2) * dp::kDegPerRad, m.max_tau_rate);
  };
  for (const auto mode : {dp::control::NmpcMode::kPaper, dp::control::NmpcMode::kConstrained}) {
    dp::control::NmpcController<3> fw;
    ASSERT_EQ(
        fw.configure(test::table2_model(), test::paper_params(9.0, mode), test::table3_limits()),
        Status::kOk);
    print(mode == dp::control::NmpcMode::kPaper ? "firmware paper" : "firmware constrained",
          dp::sim::run_move(fw, plant, sc, lim));
  }
  auto ip = peer::make_ipopt_controller(peer::IpoptNmpcKind::kPaperCost, test::table2_model(),
                                        test::paper_params(9.0), test::table3_limits());
  print("ipopt paper cost", dp::sim::run_move(*ip, plant, sc, lim));
  auto s = ip->summary();
  std::printf("  median %.2f ms p99 %.2f ms it %.2f failures %zu\n", 1e3 * s.median_solve_s,
              1e3 * s.p99_solve_s, s.mean_iterations, s.failures);
  auto lh = peer::make_ipopt_controller(peer::IpoptNmpcKind::kLongHorizon, test::table2_model(),
                                        test::paper_params(9.0), test::table3_limits());
  std::map<std::string, int> statuses;
  print("ipopt long horizon",
        dp::sim::run_move(*lh, plant, sc, lim,
                          [&](double, const dp::sim::State6&, const ControllerOutput&) {
                            ++statuses[lh->last_stats().status_name];
                          }));
  for (const auto& [name, count] : statuses) {
    std::printf("  %s: %d\n", name.c_str(), count);
  }
  s = lh->summary();
  std::printf("  median %.2f ms p99 %.2f ms it %.2f failures %zu\n", 1e3 * s.median_solve_s,
              1e3 * s.p99_solve_s, s.mean_iterations, s.failures);
}

}  // namespace
